# Helpers shared by every folder: one library per top folder, one warnings target.

add_library(starsim_warnings INTERFACE)
# Bit-identical output on every machine: never let the compiler fuse a*b+c
# into an FMA on one target and not on another. -fno-trapping-math only
# drops the promise to keep floating-point exception flags exact (nothing
# reads them), which lets branch-free selects vectorise; values are unchanged.
target_compile_options(starsim_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off -fno-trapping-math>)
target_compile_options(starsim_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
if(STARSIM_WERROR)
  target_compile_options(starsim_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
# The sanitizer build (scripts/sanitize.sh, run by .ci/run). Only starsim's
# own code is instrumented; the Debian libraries (static Ceres included) are
# not. EIGEN_MALLOC_ALREADY_ALIGNED=1 keeps Eigen on plain malloc, the
# allocator the packaged Ceres was built with: under ASan Eigen would
# otherwise switch to its handmade aligned malloc, and a Ceres free() of such
# a block is reported (an artefact of mixing builds, not a bug).
set(STARSIM_TEST_ENVIRONMENT "")
if(STARSIM_ENABLE_ASAN)
  target_compile_options(starsim_warnings INTERFACE -fsanitize=address -fno-omit-frame-pointer)
  target_compile_definitions(starsim_warnings INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  target_link_options(starsim_warnings INTERFACE -fsanitize=address)
  list(APPEND STARSIM_TEST_ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1"
       "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp")
endif()
if(STARSIM_ENABLE_UBSAN)
  target_compile_options(starsim_warnings INTERFACE -fsanitize=undefined -fno-sanitize-recover=all)
  target_link_options(starsim_warnings INTERFACE -fsanitize=undefined)
  list(APPEND STARSIM_TEST_ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# starsim_add_library(NAME SRCS ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates starsim_NAME with the alias starsim::NAME; includes are root-relative.
function(starsim_add_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(starsim_${name} STATIC ${ARG_SRCS})
  add_library(starsim::${name} ALIAS starsim_${name})
  target_include_directories(starsim_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(starsim_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} starsim_warnings)
endfunction()

# starsim_add_test(NAME SRCS ... DEPS ... [LABEL unit|e2e|peer])
# Registers the CTest name <folder>/<NAME>, e.g. optics/camera_test.
function(starsim_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SRCS;DEPS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(target ${folder}_${name})
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main starsim_warnings)
  add_test(NAME ${folder}/${name} COMMAND ${target})
  set_tests_properties(${folder}/${name} PROPERTIES LABELS ${ARG_LABEL}
    ENVIRONMENT "STARSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};STARSIM_BINARY=$<TARGET_FILE:starsim>;${STARSIM_TEST_ENVIRONMENT}")
endfunction()
