// libFuzzer target: what `starsim merge` and `run --resume` read back from a
// study directory. Byte 0 picks (mod 3):
//   0: <out>/study.json (ReadStudyJson), then its scenario text through the
//      study or dataset parser, as merge does;
//   1: a block's trials.csv and stars.csv (CheckBlockRecords); the text is
//      split at the first NUL, bytes 1-2 give the block's first trial and size;
//   2: a dataset frame record (ReadDatasetRecord).
// Bad input must throw InputError only.
#include <algorithm>
#include <string>

#include "core/errors.h"
#include "fuzz/fuzz_file.h"
#include "studies/dataset.h"
#include "studies/merge.h"
#include "studies/study.h"
#include "studies/study_report.h"

namespace ss = starsim::scenarios;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const int pick = data[0] % 3;
  try {
    if (pick == 0) {
      const starsim::fuzz::TempInput input(data + 1, size - 1, "records", ".json");
      const ss::StudyJsonContents c = ss::ReadStudyJson(input.path());
      if (c.kind == "study") ss::ParseStudyScenario(c.scenario_text, input.path());
      else ss::ParseDatasetScenario(c.scenario_text, input.path());
    } else if (pick == 1) {
      const std::string text(reinterpret_cast<const char*>(data) + 3, size - 3);
      const size_t nul = std::min(text.find('\0'), text.size());
      const int64_t first = data[1], last = first + 1 + data[2] % 16;
      ss::CheckBlockRecords("trials.csv", text.substr(0, nul), "stars.csv", nul < text.size() ? text.substr(nul + 1) : "",
                            first, last, 1 + data[2] / 16);
    } else {
      const starsim::fuzz::TempInput input(data + 2, size - 2, "records", ".json");
      ss::ReadDatasetRecord(input.path(), data[1]);
    }
  } catch (const starsim::InputError&) {
  }
  return 0;
}
