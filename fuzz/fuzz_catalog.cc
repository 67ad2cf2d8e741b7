// libFuzzer target: the three catalog readers (sim/catalog.h) on arbitrary
// text. The first byte picks the format; bad input must throw InputError only.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/errors.h"
#include "sim/catalog.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: starsim::sim::ParseStarsimCsv(text, "fuzz.csv"); break;
      case 1: starsim::sim::ParseHipMain(text, "hip_main.dat"); break;
      default: starsim::sim::ParseBsc5(text, "catalog"); break;
    }
  } catch (const starsim::InputError&) {
  }
  return 0;
}
