# Calibration tests: each test one line.
starsim_add_test(lab_model_test SRCS lab_model_test.cc DEPS starsim::calib)
starsim_add_test(centroid_crb_test SRCS centroid_crb_test.cc DEPS starsim::calib)
starsim_add_test(thesis_scurve_test SRCS thesis_scurve_test.cc DEPS starsim::calib)
starsim_add_test(detection_test SRCS detection_test.cc DEPS starsim::calib)
starsim_add_test(detection_scenario_test SRCS detection_scenario_test.cc DEPS starsim::calib starsim::scenarios)
starsim_add_test(attitude_test SRCS attitude_test.cc DEPS starsim::calib)
starsim_add_test(photon_transfer_test SRCS photon_transfer_test.cc DEPS starsim::calib)
starsim_add_test(dark_fpn_test SRCS dark_fpn_test.cc DEPS starsim::calib)
