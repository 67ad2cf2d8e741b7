# The default lab rig of `starsim lab render` (docs/lab.md documents every key).
# A thesis-like projector star simulator (Dzamba 2009, sections 2.1.3-2.2):
# an NEC LT245-class LCD projector 1.5 m from a slightly tilted matte screen,
# the prototype star tracker 15 cm beside the projector, turned to look at
# the screen centre. Projected points: the 8 x 6 grid of Table 2.2, all in
# one frame.
seed: 1
threads: 0                 # 0 = all cores; never changes the output
exposure_s: 0.0005
samples_per_pixel: 16      # a perfect square: k x k points on the pixel and on the lens aperture
projector:
  width_px: 1024           # section 2.1.3
  height_px: 768
  pitch_um: 6.45
  focal_length_mm: 22.1    # the true focal length (zoom); F_P = focal / nominal
  nominal_focal_length_mm: 22.1
  fill_factor: 0.8         # open part of each LCD pixel (screen door); assumption
  white_power_w: 8.0       # ~2500 lm at ~300 lm/W; assumption
  gamma: 2.2
  black_level: 0.0025      # LCD leak, 1/400 contrast; assumption
  vignetting_cos_power: 0
  color_temperature_k: 6500
  distortion: {model: none}
screen:
  distance_m: 1.5          # D_pl, along the projector boresight
  tilt_x_deg: 2.0          # Phi_pl
  tilt_y_deg: -3.0         # Theta_pl
  reflectance: 0.85        # Lambertian
  width_m: 2.0
  height_m: 1.5
  shape: plane             # or mesh (curvature_radius_m, waviness_amplitude_mm, waviness_period_mm, mesh_cells)
sensor:
  position_m: [0.15, 0.05, 0.02]   # S_P, projector frame
  euler_123_deg: [1.8, -5.5, 0.7]  # Phi_s, Theta_s, Psi_s: R_PS = R1 R2 R3
  focus_distance_m: 0      # 0 = the screen along the sensor boresight
  nominal_focal_length_mm: 12
  camera:                  # the thesis prototype (optics/camera.h defaults)
    width_px: 2592
    height_px: 1944
    pitch_um: 2.2
    focal_length_mm: 12
    aperture_mm: 6
    transmission: 0.85
    distortion: {model: thesis_radial, k: 0.02, center_px: [1310, 960]}
detector:
  bayer: GRBG
pattern:
  kind: grid               # grid | triangle | image | uniform
  grid: [8, 6]             # columns x rows (Table 2.2: 8x6, 12x9, 16x12, 20x15)
  span: 0.8
  per_frame: all           # all | one
  sigma_px: 1.5            # BVN spot, projector pixels (eq. 2.30-2.32)
  rho: 0.0
  amplitude: 1.0
  background: 0.0
  linearize: true
output:
  prefix: lab
  formats: [fits, exr, png16, preview, truth]
