#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/errors.h"

namespace starsim {
namespace fs = std::filesystem;

void WriteFileAtomically(const fs::path& path,
                         const std::function<void(const fs::path&)>& write) {
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code rename_error;
  fs::rename(tmp, path, rename_error);
  if (rename_error) {
    fs::remove(tmp, ec);
    throw InputError(path.string(), "", "cannot rename the finished file into place: " + rename_error.message());
  }
}

void WriteTextAtomically(const fs::path& path, std::string_view text) {
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), "", std::string("cannot create file: ") + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) throw InputError(path.string(), "", "write failed (disk full?)");
  });
}

std::string ReadFileToString(const fs::path& path) {
  // A directory would read as empty text, a device (/dev/zero) forever; pipes
  // (a shell's <(...)) are fine.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!ec && (fs::is_directory(st) || fs::is_character_file(st) || fs::is_block_file(st))) {
    throw InputError(path.string(), "", "not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "read failed");
  return os.str();
}

void EnsureWritableDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir.string(), "output directory", "cannot create directory: " +
                     (ec ? ec.message() : std::string("exists and is not a directory")));
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(dir.string(), "output directory",
                     std::string("directory is not writable: ") + std::strerror(errno));
  }
}

}  // namespace starsim
