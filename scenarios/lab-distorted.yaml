# A lab rig the thesis model does not describe exactly (docs/lab_calibration.md):
# the default rig (default_lab.yaml) with a projector lens of radial
# distortion (Brown-Conrady k1 about the LCD centre, radii normalised by the
# projector focal length: +0.9 % at the LCD corner), a slightly curved screen
# (a concave spherical bow of radius 8 m: about 5 mm sag at the corners of the
# projected image), and the sensor 0.4 m beside the projector, where the
# bow's parallax shows. The extended model of calib/lab_model.h (k1_P, k2_P,
# kappa_pl = 1/R) describes it; the 14-parameter model leaves structured
# residuals. Keys not given here take the default rig's values.
projector:
  distortion: {model: brown_conrady, k1: 0.25}
screen:
  shape: mesh
  width_m: 0.8             # just larger than the projected image, for a fine mesh
  height_m: 0.6
  mesh_cells: 256          # 3 mm cells: flat-facet sag 0.15 um
  curvature_radius_m: 8.0
sensor:
  position_m: [0.40, 0.05, 0.02]
  euler_123_deg: [1.8, -14.9, 0.7]   # looking at the screen centre
