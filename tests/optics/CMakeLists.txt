starsim_add_test(camera_test SRCS camera_test.cc DEPS starsim::optics)
starsim_add_test(psf_test SRCS psf_test.cc DEPS starsim::optics)
starsim_add_test(seidel_test SRCS seidel_test.cc DEPS starsim::optics)
starsim_add_test(psf_map_cli_test SRCS psf_map_cli_test.cc DEPS starsim::core LABEL e2e)
