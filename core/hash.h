// FNV-1a 64-bit hash of a text, as 16 hex digits (core/hash.h): the
// scenario hash written into every truth file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace starsim {

inline std::string Fnv1aHex(std::string_view text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace starsim
