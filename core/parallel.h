// Deterministic parallel loops (core/parallel.h).
//
// Work is split into fixed chunks of rows; results never depend on the thread
// count because every random draw is keyed by its pixel (core/random.h), not by
// the thread that makes it.
#pragma once

#include <cstdint>
#include <functional>

namespace starsim {

// Number of worker threads to use: `requested` if > 0, else the hardware count.
int ResolveThreadCount(int requested);

// Calls body(begin, end) over [0, n) split into chunks, on `threads` threads.
void ParallelFor(int64_t n, int threads, const std::function<void(int64_t begin, int64_t end)>& body);

}  // namespace starsim
