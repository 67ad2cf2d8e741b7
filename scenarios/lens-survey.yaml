# The chapter 4 lens survey (Dzamba 2009 sections 4.2-4.5; docs/lens_survey.md):
# a pinhole at a collimator, the sensor on a 3-axis platform, 756 images
# (21 off-axis rings x 36 rotations about the boresight), every PSF fitted
# with a bivariate normal (eq. 4.4-4.7), then the 13-parameter lens model.
#   starsim run scenarios/lens-survey.yaml -o out/lens
kind: lens-survey
seed: 1
threads: 0                   # 0 = all cores; never changes the output
camera:                      # the thesis prototype (section 1.2): MT9P031-class, 12 mm F/2
  width_px: 2592
  height_px: 1944
  pitch_um: 2.2
  focal_length_mm: 12.0
  f_number: 2.0
lens:                        # Seidel coefficients, um of OPD (optics/seidel.h); the focus is detector_mount.iz_um
  w040_um: 0.05              # spherical
  w131_um: 0.10              # coma
  w222_um: 0.20              # astigmatism   } dominant (section 4.3)
  w220_um: 0.10              # field curvature}
  w311_um: -4.5              # distortion: 0.5 % barrel at the corner
source:
  distance_m: 0              # 0 = collimated; else the pinhole's distance
  collimator_focal_length_mm: 500
  offset_x_mm: 1.0           # L_x, L_y: pinhole offset in the collimator focal plane (truth)
  offset_y_mm: -0.6
  lamp_temperature_k: 6000   # xenon-like continuum as a blackbody
  wavelengths_per_channel: 3 # equal-electron nodes per Bayer channel
  green_electrons: 30000     # electrons of the spot in the green channel (peak ~60 % of full well on axis)
  exposure_s: 0.05
platform:
  noise_deg: 0.002           # 1 sigma per joint (section 4.2.1)
scan:                        # section 4.4: rotations about the boresight x growing off-axis angles
  rings: 21
  rolls: 36
  off_axis_min_deg: 0.5      # the hole in the middle of Figs 4.6-4.8
  off_axis_max_deg: 15.0     # the corner is 16.5 deg; spots off the sensor are counted and excluded
detector_mount:              # truth: detector orientation C_SI = Rz(psi) Ry(theta) Rx(phi) and position
  phi_deg: 0.05
  theta_deg: -0.03
  psi_deg: 0.2
  ix_um: 15
  iy_um: -10
  iz_um: -13.6               # design focus -14.4 um (W020 = 0.45 um) plus a 0.8 um mounting error
rig:
  window_px: 32              # frame window around each spot
  samples_per_pixel: 6       # Fourier sampling: Q = lambda F# / dx >= 2 at 400 nm
  grid_n: 120
  read_noise_e: 2.0
  fixed_pattern: false
survey:
  window_half_px: 7          # 15 x 15 fit window
  min_peak_snr: 20
  map_cells_x: 24
  map_cells_y: 18
fit:
  initial_iz_um: -14.4       # design focus; every other parameter starts at zero
  max_iterations: 30
  mismatch_px: 5
  fixed: []
output:
  frames: false              # true: FITS frames + angles.csv for `starsim calibrate lens`
