starsim_add_test(camera_test SRCS camera_test.cc DEPS starsim::optics)
starsim_add_test(psf_test SRCS psf_test.cc DEPS starsim::optics)
starsim_add_test(spectrum_test SRCS spectrum_test.cc DEPS starsim::optics)
