# The version and the source commit go into every truth file.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)
starsim_add_library(core
  SRCS errors.cc atomic_file.cc random.cc batch_random.cc memory.cc parallel.cc plot.cc spectrum.cc progress.cc
  PUBLIC_DEPS Threads::Threads
  PRIVATE_DEPS PkgConfig::PLPLOT)
target_include_directories(starsim_core PUBLIC ${RANDOM123_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
