// Process-wide memory policy for frame-sized buffers (core/memory.h).
#pragma once

namespace starsim {

// Keeps freed frame-sized blocks (up to 32 MB) in the heap for reuse instead
// of returning them to the kernel, in one arena for all threads:
// first-touching a fresh 20 MB frame costs more in page faults than
// rendering it (docs/performance.md). Call once at the start of a program
// that renders many frames; results are unchanged.
void ReuseLargeAllocations();

}  // namespace starsim
