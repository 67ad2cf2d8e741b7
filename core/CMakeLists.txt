starsim_add_library(core
  SRCS errors.cc atomic_file.cc random.cc batch_random.cc memory.cc parallel.cc plot.cc
  PUBLIC_DEPS Threads::Threads
  PRIVATE_DEPS PkgConfig::PLPLOT)
target_include_directories(starsim_core PUBLIC ${RANDOM123_INCLUDE_DIR})
