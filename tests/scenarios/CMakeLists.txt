starsim_add_test(scenario_test SRCS scenario_test.cc DEPS starsim::scenarios GTest::gmock)
