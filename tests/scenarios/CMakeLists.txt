starsim_add_test(scenario_test SRCS scenario_test.cc DEPS starsim::scenarios GTest::gmock)
starsim_add_test(detector_calibration_test SRCS detector_calibration_test.cc DEPS starsim::scenarios GTest::gmock)
