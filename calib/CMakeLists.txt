# Calibration algorithms: detection and centroiding, attitude, photon
# transfer, lab/detector/lens fits. calib never links sim (docs/design.md).
# Each group of sources on its own lines.
starsim_add_library(calib
  SRCS
    # photon transfer (EMVA 1288)
    photon_transfer.cc dark_fpn.cc
    # detection, centroiding, Cramér–Rao bound, attitude
    detection.cc centroid.cc cramer_rao.cc attitude.cc mock_pattern.cc
    # lab forward model (eq. 2.1–2.25)
    lab_model.cc lab_calibration.cc
    psf_survey.cc lens_calibration.cc  # lens survey, chapter 4 (docs/lens_survey.md)
    star_id_database.cc star_id.cc  # lost-in-space identification (docs/star_id.md)
    psf_fit.cc  # PSF-matched centroiding (issue 21)
  PUBLIC_DEPS starsim::core starsim::optics starsim::detector Eigen3::Eigen Ceres::ceres)
target_link_libraries(starsim_calib PRIVATE nlohmann_json::nlohmann_json)
