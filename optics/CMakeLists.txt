pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
starsim_add_library(optics
  SRCS camera.cc distortion.cc psf.cc seidel.cc sampled_epsf.cc
  PUBLIC_DEPS starsim::core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::FFTW3F)
