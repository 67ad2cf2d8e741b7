starsim_add_test(study_test SRCS study_test.cc DEPS starsim::studies GTest::gmock)
