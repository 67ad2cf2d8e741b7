starsim_add_test(random_test SRCS random_test.cc DEPS starsim::core)
