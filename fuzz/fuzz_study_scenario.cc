// libFuzzer target: the study and dataset scenario parsers (scenarios/study.h
// ParseStudyScenario, scenarios/dataset.h ParseDatasetScenario), which also
// check every sweep value through the sky-scenario parser. Byte 0 picks the
// parser (even: study, odd: dataset), the rest is the YAML text; bad input
// must throw InputError only.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/errors.h"
#include "studies/dataset.h"
#include "studies/study.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      starsim::studies::ParseStudyScenario(text, "fuzz.yaml");
    } else {
      starsim::studies::ParseDatasetScenario(text, "fuzz.yaml");
    }
  } catch (const starsim::InputError&) {
  }
  return 0;
}
