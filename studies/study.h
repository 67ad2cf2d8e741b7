// Monte Carlo studies and ground-truth datasets at scale (studies/study.h;
// docs/studies.md).
//
// A study runs T trials of a base sky scenario with swept keys
// (studies/study_spec.h) in blocks (studies/blocks.h); a trial's randomness
// is keyed by (seed, trial) only, so records never depend on the thread
// count, shard or order, and a whole run, like `starsim merge`
// (studies/merge.h), concatenates the blocks in order and derives every
// summary from that text: N merged shards are byte-identical to one run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studies/blocks.h"
#include "studies/study_spec.h"

namespace starsim::studies {

StudyOutcome RunStudy(const StudyScenario& study, const RunControl& control);

}  // namespace starsim::studies
