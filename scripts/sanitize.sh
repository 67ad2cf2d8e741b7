#!/usr/bin/env bash
# The sanitizer build (issue 12): starsim's code with AddressSanitizer and
# UndefinedBehaviorSanitizer (gcc, -O2) in ./build-asan, then the tests. Any
# ASan, LeakSanitizer or UBSan report fails its test (the environment is set
# per test in cmake/StarsimHelpers.cmake; leak suppressions in
# tests/sanitizers/lsan.supp).
#
#   scripts/sanitize.sh            the whole suite (every target is built)
#   scripts/sanitize.sh --ci       the subset .ci/run runs, to keep CI short: the
#                                  libraries, the starsim command and the tests of
#                                  every parser, reader and writer, the bad-input
#                                  catalogue, full disk, kill-and-resume and
#                                  determinism (the physics tests are left to
#                                  the whole-suite run)
# Further arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
CI_TESTS=(core/random_test core/batch_random_test detector/file_io_test detector/pixel_format_test
  detector/v4l2_capture_test sim/catalog_test scenarios/scenario_test studies/study_test scenarios/determinism_test
  bad_inputs/bad_input_test bad_inputs/full_disk_test)
targets=()
filter=()
if [ "${1:-}" = "--ci" ]; then
  shift
  targets=(--target starsim)
  for t in "${CI_TESTS[@]}"; do targets+=("${t//\//_}"); done  # CTest folder/name -> target folder_name
  filter=(-R "^($(IFS='|'; echo "${CI_TESTS[*]}"))\$")
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DSTARSIM_ENABLE_ASAN=ON -DSTARSIM_ENABLE_UBSAN=ON -DSTARSIM_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j"$(nproc)" "${targets[@]}"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 1800 "${filter[@]}" "$@"
