// libFuzzer target: the sky scenario YAML parser (scenarios/scenario.h,
// ParseSkyScenario) on arbitrary text; bad input must throw InputError only.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    starsim::scenarios::ParseSkyScenario(text, "fuzz.yaml");
  } catch (const starsim::InputError&) {
  }
  return 0;
}
