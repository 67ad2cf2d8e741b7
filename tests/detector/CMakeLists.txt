starsim_add_test(detector_model_test SRCS detector_model_test.cc DEPS starsim::detector GTest::gmock)
starsim_add_test(file_io_test SRCS file_io_test.cc DEPS starsim::detector)
