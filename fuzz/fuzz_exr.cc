// libFuzzer target: the OpenEXR frame reader (detector/exr_io.h, ReadExr) and
// the frame metadata it carries in attributes, on arbitrary bytes; bad input
// must throw InputError only.
#include "core/errors.h"
#include "detector/exr_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const starsim::fuzz::TempInput input(data, size, "exr", ".exr");
  try {
    starsim::detector::ReadExr(input.path());
  } catch (const starsim::InputError&) {
  }
  return 0;
}
