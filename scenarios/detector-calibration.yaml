# Detector calibration of Dzamba (2009) chapter 3, simulated end to end:
#   starsim run scenarios/detector-calibration.yaml -o out_detcal
# renders 100 darks and 56 card positions of 4 flats on the full 5 MP
# sensor, builds the dark reference and the Healey-Kondepudy gain map,
# and evaluates them against the simulated detector's truth, on an
# independent flat (the Table 3.1 analog) and on star frames (faint-star
# detection and centroids with and without the correction). Every key is
# documented in docs/detector.md (Calibration).
kind: detector-calibration
seed: 3009
threads: 0
sky:                        # overrides of the embedded default sky scenario (docs/scenario.md)
  exposure_s: 1.0           # darks, flats and star frames all at this exposure
  detector:
    prnu_fraction: 0.01     # the issue's 1% PRNU
    temperature_c: 30.0     # a warm low-cost tracker: dark 25.7 e-/s, DSNU 7.1 e-/s
calibration:
  dark_frames: 100          # n_dark (eq. 3.4)
  sigma_clip: false         # sigma-clipped mean of the darks instead of the plain mean
  positions: 56             # n1 card positions (section 3.3)
  frames_per_position: 4    # n2 (eq. 3.5)
  window_px: 19             # W (eq. 3.8)
  outlier_p: 3.0            # p (eq. 3.12)
  min_illumination_change: 0.01   # section 3.4.1 check: the card must move
  card:                     # the calibration card as the moving camera sees it
    level_fraction: 0.4     # mean signal, fraction of the full well
    level_spread: 0.25      # +-25% lamp/reflectance change between positions
    gradient: 0.3           # linear fall-off across the sensor, random direction per position
    vignetting: -0.3        # camera-fixed cos^4-like fall-off (curvature over the sensor)
    ripple_amplitude: 0.03  # card texture: 3% waves of period 400 px that move with the card
    ripple_period_px: 400
    shift_px: 300           # card shift between positions, uniform in +-300 px
    lamp_rgb: [0.8, 1.0, 0.6]   # the R, G, B response to the lamp
  storage:
    dark_step_dn: 0.5       # section 3.5.1 compact form
    gain_bytes: 1
  write_frames: false       # also write the darks and flats as FITS (darks/, flats/)
evaluation:
  check_frames: 16          # independent flats for the Table 3.1 analog (eq. 3.14)
  star_frames: 20           # sky frames for faint-star detection and centroiding
sweep:                      # each list is swept with the others at their calibration values
  enabled: true
  size_px: 256              # centred window for the sweep (the floor does not depend on size)
  positions: [8, 16, 32, 56, 112]
  frames_per_position: [1, 2, 4, 8, 16]
  window_px: [5, 9, 19, 41, 81]
  outlier_p: [1.0, 2.0, 3.0, 5.0, 1000.0]
