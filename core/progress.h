// The one progress reporter of every long command (core/progress.h).
//
// On a terminal: one line redrawn in place, "label [#####.....] done/total
// rate/s ETA s". In a log (stderr not a terminal): a plain line "progress:
// label done/total (rate/s, ETA s)" at every tenth of the work, at least
// every 30 s, and at the end. Progress goes to stderr; it never changes an
// output file.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace starsim {

class ProgressMeter {
 public:
  ProgressMeter(std::string label, int64_t total, bool quiet = false);
  void Add(int64_t n = 1);       // thread-safe
  void Set(int64_t done);        // thread-safe; for callers that count themselves
 private:
  struct State;
  std::shared_ptr<State> s_;
};

// The (stage, done, total) callback the libraries take for multi-stage work:
// a new meter whenever the stage or the total changes.
using StageProgress = std::function<void(const std::string& stage, int done, int total)>;
StageProgress MakeStageProgress(bool quiet = false);

// The (done, total) callback of single-stage work, labelled `label`.
std::function<void(int done, int total)> MakeStageProgressFor(const std::string& label, bool quiet = false);

}  // namespace starsim
