# The embedded default scenario: the thesis prototype camera (Dzamba 2009,
# section 1.2) looking at Orion. `starsim render` with no arguments renders it.
# Every key is documented in docs/scenario.md.
kind: sky
seed: 20091
frames: 1
catalog:
  source: embedded          # the Hipparcos V <= 8 catalog built into starsim
  mag_limit: 8.0
attitude:
  ra_deg: 83.8              # Orion: between the belt and the sword
  dec_deg: -1.0
  roll_deg: 180.0           # image +y (down the rows) points south: north up, east left
exposure_s: 1.0             # long enough for SNR > 50 on V <~ 3.5 stars
sky_background_vmag_per_arcsec2: 22.0   # dark sky, zodiacal-light level
camera:
  width_px: 2592
  height_px: 1944
  pitch_um: 2.2
  focal_length_mm: 12.0
  aperture_mm: 6.0          # F/2.0
  transmission: 0.85
  distortion:
    model: none
psf:
  model: seidel             # Fourier-optics Seidel lens (docs/lens_model.md); the thesis prototype below
  w020_um: 0.45             # defocus: a 3.3-px disc on the axis (a star covers ~3x3 to 5x5 pixels)
  w040_um: 0.05             # spherical
  w131_um: 0.10             # coma: centroid 0.18 px outward at the corner
  w222_um: 0.20             # astigmatism  } dominant (thesis section 4.3): ellipses growing with H^2
  w220_um: 0.10             # field curvature }
  w311_um: -4.5             # distortion: -8.2 px (-0.5%, barrel) at the corner
detector:                   # thesis prototype, MT9P031 class; sources in docs/detector.md
  bayer: GRBG
  adc_bits: 12
  gain_dn_per_e: 0.618      # (4095 - 100) DN over the full well
  full_well_e: 6457         # MT9P031 SNR_max 38.1 dB
  black_level_dn: 100
  read_noise_e: 2.0         # MT9P031 dynamic range 70.1 dB
  dark_current_e_per_s: 10.8  # thesis 3.3: dark level grows 6 DN from 0.1 to 1 s
  temperature_c: 20.0
  prnu_fraction: 0.0067     # thesis Table 3.1: 11.8 DN of FPN removed at ~1750 DN
  dsnu_e_per_s: 3.0
  hot_pixel_fraction: 1.0e-4
output:
  prefix: frame
  formats: [fits, exr, png16, preview, truth]
