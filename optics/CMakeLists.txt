starsim_add_library(optics
  SRCS camera.cc distortion.cc psf.cc spectrum.cc
  PUBLIC_DEPS starsim::core Eigen3::Eigen)
