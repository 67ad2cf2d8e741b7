starsim_add_test(catalog_test SRCS catalog_test.cc DEPS starsim::sim)
starsim_add_test(attitude_test SRCS attitude_test.cc DEPS starsim::sim)
starsim_add_test(sky_renderer_test SRCS sky_renderer_test.cc DEPS starsim::sim)
