#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-fuzz and
# runs each for RUNS executions from its seed corpus (fuzz/corpus/<target>).
# Usage: scripts/fuzz.sh [RUNS (default 100000)] [TARGET ...]
# FUZZ_SECONDS=S stops each target after S seconds if RUNS is not reached first.
# Any crash, leak or sanitizer report stops the run with a non-zero status and
# leaves the reproducer as build-fuzz/artifacts/<target>/crash-*.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-100000}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(catalog pixel_format fits exr png sky_scenario study_scenario study_records)
build=${STARSIM_FUZZ_BUILD:-$root/build-fuzz}
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTARSIM_FUZZ=ON \
  -DSTARSIM_BUILD_TESTS=OFF -DSTARSIM_BUILD_BENCHMARKS=OFF >/dev/null
for t in "${targets[@]}"; do
  make -C "$build" -j"${JOBS:-1}" "fuzz_$t" >/dev/null
done
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export ASAN_OPTIONS=detect_leaks=1
for t in "${targets[@]}"; do
  work="$build/corpus/$t" artifacts="$build/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  # New inputs go to the scratch corpus; the seeds in the repo stay as they are.
  echo "fuzz_$t: $runs runs" >&2
  log="$build/fuzz_$t.log"
  status=0
  "$build/fuzz/fuzz_$t" -runs="$runs" -max_total_time="${FUZZ_SECONDS:-0}" -max_len=16384 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$artifacts/" "$work" "$root/fuzz/corpus/$t" >"$log" 2>&1 || status=$?
  grep -E "^Done [0-9]+ runs|ERROR|SUMMARY|crash-|leak-|timeout-" "$log" >&2 || true
  [ "$status" -eq 0 ] || { echo "fuzz_$t: FAILED (status $status; log $log, reproducers in $artifacts)" >&2; exit 1; }
done
echo "fuzz: every target finished without a report (counts in the Done lines above)" >&2
