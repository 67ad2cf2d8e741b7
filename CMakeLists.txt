cmake_minimum_required(VERSION 3.25)
project(starsim VERSION 0.1.0 LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STARSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STARSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STARSIM_WERROR "Treat warnings as errors" OFF)
option(STARSIM_ENABLE_ASAN "Build with AddressSanitizer" OFF)
option(STARSIM_ENABLE_UBSAN "Build with UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(StarsimHelpers)

# Every dependency is a Debian 12 package (scripts/install_deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CFITSIO REQUIRED IMPORTED_TARGET cfitsio)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(embree 3 REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)  # sim/ only: time scales, apparent place

# The version and the source commit go into every truth file.
# -DSTARSIM_GIT_DESCRIBE=... fixes it (byte comparisons across commits).
if(NOT STARSIM_GIT_DESCRIBE)
  execute_process(COMMAND git describe --always --dirty --tags
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    OUTPUT_VARIABLE STARSIM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT STARSIM_GIT_DESCRIBE)
  set(STARSIM_GIT_DESCRIBE "unknown")
endif()

add_subdirectory(core)
add_subdirectory(optics)
add_subdirectory(detector)
add_subdirectory(sim)
add_subdirectory(calib)
add_subdirectory(scenarios)
add_subdirectory(studies)
add_subdirectory(app)
add_subdirectory(fuzz)  # libFuzzer targets, only with -DSTARSIM_FUZZ=ON (fuzz/CMakeLists.txt)

if(STARSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(STARSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
