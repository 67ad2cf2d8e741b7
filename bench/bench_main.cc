// The main() of every benchmark: Google Benchmark's, after the same memory
// policy as the starsim command (core/memory.h), so frame buffers are reused
// as they are in a real run.
#include <benchmark/benchmark.h>

#include "core/memory.h"

int main(int argc, char** argv) {
  starsim::ReuseLargeAllocations();  // as the starsim command does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
