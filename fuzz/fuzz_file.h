// The fuzz input as a per-process temporary file, for readers that take a
// path (cfitsio, OpenEXR, libpng, the study records); removed when done.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace starsim::fuzz {

class TempInput {
 public:
  // Writes the bytes to <tmp>/starsim_fuzz_<name>_<pid><suffix>.
  TempInput(const uint8_t* data, size_t size, const std::string& name, const std::string& suffix)
      : path_((std::filesystem::temp_directory_path() /
               ("starsim_fuzz_" + name + "_" + std::to_string(::getpid()) + suffix)).string()) {
    if (std::FILE* f = std::fopen(path_.c_str(), "wb")) {
      std::fwrite(data, 1, size, f);
      std::fclose(f);
    }
  }
  ~TempInput() { std::remove(path_.c_str()); }
  TempInput(const TempInput&) = delete;
  TempInput& operator=(const TempInput&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace starsim::fuzz
