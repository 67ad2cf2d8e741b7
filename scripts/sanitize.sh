#!/usr/bin/env bash
# The sanitizer build (issue 12): starsim's code with AddressSanitizer and
# UndefinedBehaviorSanitizer (gcc, -O2) in ./build-asan, then the test suite.
# Any ASan, LeakSanitizer or UBSan report fails its test (the environment is
# set per test in cmake/StarsimHelpers.cmake; leak suppressions in
# tests/sanitizers/lsan.supp). Extra arguments go to ctest, e.g. -R core/.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DSTARSIM_ENABLE_ASAN=ON -DSTARSIM_ENABLE_UBSAN=ON -DSTARSIM_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j"$(nproc)"
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 1800 "$@"
