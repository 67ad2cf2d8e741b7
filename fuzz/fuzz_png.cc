// libFuzzer target: the 16-bit PNG frame reader (detector/png_io.h,
// ReadPng16) on arbitrary bytes; bad input must throw InputError only.
#include "core/errors.h"
#include "detector/png_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const starsim::fuzz::TempInput input(data, size, "png", ".png");
  try {
    starsim::detector::ReadPng16(input.path());
  } catch (const starsim::InputError&) {
  }
  return 0;
}
