#include "core/memory.h"

#include <malloc.h>

namespace starsim {

void ReuseLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  // One arena for every thread: a worker thread's own arena lives in 64 MB
  // heaps that glibc unmaps or shrinks as frames are freed, so each frame
  // would fault its pages in again (3.8x the page faults on 2 threads,
  // ~10 µs each on this VM; docs/performance.md). Small allocations still
  // come from each thread's tcache.
  mallopt(M_ARENA_MAX, 1);
}

}  // namespace starsim
