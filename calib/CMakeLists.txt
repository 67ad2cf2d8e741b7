# Calibration algorithms (detection, centroiding, lab/detector/lens fits) arrive
# with their issues; calib never links sim.
starsim_add_library(calib
  SRCS calib.cc
  PUBLIC_DEPS starsim::core starsim::optics starsim::detector Eigen3::Eigen)
