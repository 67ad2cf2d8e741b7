// libFuzzer target: the FITS frame reader (detector/fits_io.h, ReadFits) on
// arbitrary bytes written to a temporary file (cfitsio reads files); bad
// input must throw InputError only.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/errors.h"
#include "detector/fits_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("starsim_fuzz_fits_" + std::to_string(::getpid()) + ".fits")).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    starsim::detector::ReadFits(path);
  } catch (const starsim::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
