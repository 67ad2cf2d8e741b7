# Calibration algorithms: detection and centroiding, attitude, photon
# transfer, lab/detector/lens fits. calib never links sim (DESIGN.md).
# Each group of sources on its own lines.
starsim_add_library(calib
  SRCS
    calib.cc
    # photon transfer (EMVA 1288)
    # detection, centroiding, Cramér–Rao bound, attitude
    # lab forward model (eq. 2.1–2.25)
  PUBLIC_DEPS starsim::core starsim::optics starsim::detector Eigen3::Eigen Ceres::ceres)
