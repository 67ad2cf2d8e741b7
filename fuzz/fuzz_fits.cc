// libFuzzer target: the FITS frame reader (detector/fits_io.h, ReadFits) and
// the frame metadata in its header, on arbitrary bytes written to a
// temporary file (cfitsio reads files); bad input must throw InputError only.
#include "core/errors.h"
#include "detector/fits_io.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const starsim::fuzz::TempInput input(data, size, "fits", ".fits");
  try {
    starsim::detector::ReadFits(input.path());
  } catch (const starsim::InputError&) {
  }
  return 0;
}
