// A study's results from its block records (scenarios/study_report.h).
//
// In <out>: trials.csv and stars.csv (the blocks' rows in block order),
// summary.csv (per configuration: bias, RMS, median and 95th-percentile
// radial error, mean NEES/2), summary_by_mag.csv, rms_vs_mag.png,
// error_hist.png and report.md. Every number is derived from the
// concatenated text, so a merge of shards gives the same bytes as one run.
#pragma once

#include <filesystem>
#include <vector>

#include "scenarios/study.h"

namespace starsim::scenarios {

// Reads every block from the first of `dirs` that holds it (blocks in
// several directories must be identical) and writes the results into out_dir.
void FinalizeStudy(const StudyScenario& study, const std::vector<std::filesystem::path>& dirs,
                   const std::filesystem::path& out_dir);

// The directory of `dirs` holding a block's completion record, checking that
// copies in several directories are byte-identical; InputError if none.
std::filesystem::path FindRecord(const std::vector<std::filesystem::path>& dirs, const std::string& name,
                                 const std::string& what);

}  // namespace starsim::scenarios
