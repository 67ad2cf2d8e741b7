// The block engine shared by studies and datasets (studies/blocks.h;
// docs/studies.md).
//
// Trials are grouped in blocks of block_trials; a block is the unit of work,
// of completion and of resume:
//   <out>/study.json                 the study (canonical text, hash, version): what --resume and merge check
//   <out>/records/block_NNNNNNNN.*   each block's rows, written atomically, the completion record last
// Blocks run in parallel on all cores. `--shard i/N` runs the blocks b with
// b mod N = i. A killed run continues with --resume: finished blocks are
// kept, the rest are redone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "studies/study_spec.h"

namespace starsim::studies {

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

struct StudyOutcome {
  int64_t blocks_run = 0, blocks_skipped = 0;  // skipped: already complete (--resume)
  bool finalized = false;                      // false for a shard of several
  double seconds = 0;
};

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

// The first field in which two study.json texts differ ("" if none).
std::string FirstDifference(const std::string& have, const std::string& want);

// The exact text of <out>/study.json for a study or dataset.
std::string StudyJson(const std::string& kind, const StudyBase& base, const std::string& canonical_text);

// <dir>/study.json as StudyJson wrote it: its exact text, kind ("study" or
// "dataset") and scenario text. InputError naming the file for anything else
// (not JSON, a field missing or of the wrong type).
struct StudyJsonContents {
  std::string text, kind, scenario_text;
};
StudyJsonContents ReadStudyJson(const std::filesystem::path& path);

}  // namespace starsim::studies
