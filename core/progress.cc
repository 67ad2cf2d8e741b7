#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace starsim {

struct ProgressMeter::State {
  std::string label;
  int64_t total = 0, done = 0;
  bool quiet = false, tty = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last_line = start;
  int last_decile = -1;
  std::mutex mutex;
  void Report();
};

ProgressMeter::ProgressMeter(std::string label, int64_t total, bool quiet) : s_(std::make_shared<State>()) {
  s_->label = std::move(label);
  s_->total = total;
  s_->quiet = quiet;
  s_->tty = ::isatty(STDERR_FILENO) != 0;
}

void ProgressMeter::Add(int64_t n) {
  std::lock_guard<std::mutex> lock(s_->mutex);
  s_->done += n;
  s_->Report();
}

void ProgressMeter::Set(int64_t done) {
  std::lock_guard<std::mutex> lock(s_->mutex);
  s_->done = done;
  s_->Report();
}

void ProgressMeter::State::Report() {
  if (quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  if (tty) {
    const int width = 30;
    const int filled = total > 0 ? static_cast<int>(width * std::min(done, total) / total) : width;
    std::fprintf(stderr, "\r%s [%s%s] %lld/%lld  %.1f/s  ETA %.0f s ", label.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), static_cast<long long>(done), static_cast<long long>(total), rate, eta);
    if (done >= total) std::fputc('\n', stderr);
    return;
  }
  const int decile = total > 0 ? static_cast<int>(10 * done / total) : 10;
  if (decile != last_decile || std::chrono::duration<double>(now - last_line).count() > 30 || done >= total) {
    last_decile = decile;
    last_line = now;
    std::fprintf(stderr, "progress: %s %lld/%lld (%.1f/s, ETA %.0f s)\n", label.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total), rate, eta);
  }
}

StageProgress MakeStageProgress(bool quiet) {
  struct Current {
    std::string stage;
    int total = -1;
    std::unique_ptr<ProgressMeter> meter;
    std::mutex mutex;
  };
  auto current = std::make_shared<Current>();
  return [current, quiet](const std::string& stage, int done, int total) {
    std::lock_guard<std::mutex> lock(current->mutex);
    if (!current->meter || stage != current->stage || total != current->total) {
      current->stage = stage;
      current->total = total;
      current->meter = std::make_unique<ProgressMeter>(stage, total, quiet);
    }
    current->meter->Set(done);
  };
}

std::function<void(int, int)> MakeStageProgressFor(const std::string& label, bool quiet) {
  StageProgress progress = MakeStageProgress(quiet);
  return [progress, label](int done, int total) { progress(label, done, total); };
}

}  // namespace starsim
