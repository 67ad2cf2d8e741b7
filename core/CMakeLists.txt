starsim_add_library(core
  SRCS errors.cc atomic_file.cc random.cc parallel.cc
  PUBLIC_DEPS Threads::Threads)
target_include_directories(starsim_core PUBLIC ${RANDOM123_INCLUDE_DIR})
