#include "core/errors.h"

#include <cstdio>
#include <cstdlib>
#include <iomanip>

namespace starsim {
namespace {

std::string Compose(const std::string& file, const std::string& key,
                    const std::string& problem, const std::string& value,
                    const std::string& accepted) {
  std::string msg = file.empty() ? std::string("<input>") : file;
  if (!key.empty()) msg += ": " + key;
  msg += ": " + problem;
  if (!value.empty() || !accepted.empty()) {
    msg += " (";
    if (!value.empty()) msg += "got " + value;
    if (!value.empty() && !accepted.empty()) msg += "; ";
    if (!accepted.empty()) msg += "accepted: " + accepted;
    msg += ")";
  }
  return msg;
}

}  // namespace

InputError::InputError(std::string file, std::string key, std::string problem,
                       std::string value, std::string accepted)
    : std::runtime_error(Compose(file, key, problem, value, accepted)),
      file_(std::move(file)),
      key_(std::move(key)),
      value_(std::move(value)),
      accepted_(std::move(accepted)) {}

std::string FormatValue(double value) {
  std::ostringstream os;
  os << std::setprecision(17) << value;
  return os.str();
}

void CheckFailed(const char* file, int line, const char* expr,
                 const std::string& detail) {
  std::fprintf(stderr, "%s:%d: check failed: %s %s\n", file, line, expr,
               detail.c_str());
  std::abort();
}

}  // namespace starsim
