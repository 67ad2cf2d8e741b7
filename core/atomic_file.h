// Atomic output files (core/atomic_file.h).
//
// Every output is written to "<path>.tmp-<pid>" in the same folder and renamed
// onto <path> only when complete, so a crash, a full disk or a bad input never
// leaves a half-written file that looks whole.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace starsim {

// Calls write(tmp_path) and renames tmp_path onto path. If write throws, or
// the rename fails, the temporary file is removed and the error propagates
// (an InputError naming path for I/O failures).
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp_path)>& write);

// Writes bytes to path atomically.
void WriteTextAtomically(const std::filesystem::path& path, std::string_view text);

// Reads a whole file; throws InputError naming path when it cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

// Creates dir (and parents) and checks that a file can be created in it;
// throws InputError naming dir otherwise.
void EnsureWritableDirectory(const std::filesystem::path& dir);

}  // namespace starsim
