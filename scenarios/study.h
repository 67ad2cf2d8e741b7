// Monte Carlo studies and ground-truth datasets at scale (scenarios/study.h;
// docs/studies.md).
//
// A study runs T trials of a base sky scenario with swept keys
// (scenarios/study_spec.h). Trials are grouped in blocks of block_trials; a
// block is the unit of work, of completion and of resume:
//   <out>/study.json                 the study (canonical text, hash, version): what --resume and merge check
//   <out>/records/block_NNNNNNNN.*   each block's rows, written atomically, the trials file last
// Blocks run in parallel on all cores; a trial's randomness is keyed by
// (seed, trial) only, so records never depend on the thread count, shard or
// order. `--shard i/N` runs the blocks b with b mod N = i; `starsim merge`
// (and a whole run) concatenates the blocks in order and derives every
// summary from that text, so N merged shards are byte-identical to one run.
// A killed run continues with --resume: finished blocks are kept, the rest
// are redone (bit-identical, since nothing depends on what ran before).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calib/centroid.h"
#include "scenarios/study_spec.h"

namespace starsim::scenarios {

struct ShardSpec {
  int index = 0, count = 1;  // this shard runs blocks b with b mod count = index
};
// "i/N" with 0 <= i < N <= 100000; InputError naming --shard otherwise.
ShardSpec ParseShard(const std::string& text);

struct RunControl {
  std::filesystem::path out_dir = "out";
  ShardSpec shard;
  bool resume = false;
  std::optional<int> threads;  // overrides the study's threads
  bool quiet = false;          // no progress output
};

// What a centroid study measures in each trial: every star brighter than
// mag_limit whose window lies on the detector, in a window_px² window
// around it, by the estimator of calib/centroid.h, against the centroid of
// the light rendered (StarTruth::centroid_*).
struct CentroidMeasure {
  bool stamp_mode = true;   // render only the windows (else the whole frame, then cut)
  double mag_limit = 5.5;
  int window_px = 24;       // even (the Bayer phase), >= 16
  calib::CentroidMethod method = calib::CentroidMethod::kGaussMl;
  calib::BayerMode bayer = calib::BayerMode::kPerChannel;
};

struct StudyScenario {
  StudyBase base;
  CentroidMeasure measure;
  std::string canonical_text;  // the study with its base inline: what study.json stores
};

StudyScenario ParseStudyScenario(const std::string& yaml_text, const std::string& source);

struct StudyOutcome {
  int64_t blocks_run = 0, blocks_skipped = 0;  // skipped: already complete (--resume)
  bool finalized = false;                      // false for a shard of several
  double seconds = 0;
};

StudyOutcome RunStudy(const StudyScenario& study, const RunControl& control);

// The exact text of <out>/study.json for a study or dataset.
std::string StudyJson(const std::string& kind, const StudyBase& base, const std::string& canonical_text);

// <dir>/study.json as StudyJson wrote it: its exact text, kind ("study" or
// "dataset") and scenario text. InputError naming the file for anything else
// (not JSON, a field missing or of the wrong type).
struct StudyJsonContents {
  std::string text, kind, scenario_text;
};
StudyJsonContents ReadStudyJson(const std::filesystem::path& path);

// Combines the records of shard directories into out_dir (study or dataset):
// every directory must hold the same study (same hash and software version),
// and every block must be present (a block in several must be identical).
void MergeShards(const std::vector<std::filesystem::path>& shard_dirs, const std::filesystem::path& out_dir);

// ----- the block engine shared by studies and datasets ---------------------

struct BlockPlan {
  std::string kind;          // "study" or "dataset"
  std::string study_json;    // exact text of <out>/study.json
  int64_t blocks = 0;
  int threads = 1;
  std::string label;         // progress label
  // Writes block b's files into <out>/records (and elsewhere under out);
  // its completion record last.
  std::function<void(int64_t block)> run;
  std::function<bool(int64_t block)> done;  // the completion record exists
};

// Checks or creates <out>/study.json (refusing a different study, or an
// existing one without --resume), removes stale temporary files, then runs
// this shard's incomplete blocks in parallel with a progress bar.
StudyOutcome RunBlocks(const BlockPlan& plan, const RunControl& control);

// A progress line: a bar with rate and ETA on a terminal, plain lines
// (every 10% or 30 s) in a log.
class ProgressMeter {
 public:
  ProgressMeter(std::string label, int64_t total, bool quiet);
  void Add(int64_t n);  // thread-safe
 private:
  struct State;
  std::shared_ptr<State> s_;
};

}  // namespace starsim::scenarios
