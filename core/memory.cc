#include "core/memory.h"

#include <malloc.h>

namespace starsim {

void ReuseLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
}

}  // namespace starsim
