#include "studies/blocks.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/version.h"

namespace starsim::studies {
namespace fs = std::filesystem;

// Names the first field in which two study.json texts differ.
std::string FirstDifference(const std::string& have, const std::string& want) {
  nlohmann::json a, b;
  try {
    a = nlohmann::json::parse(have);
    b = nlohmann::json::parse(want);
  } catch (const std::exception&) {
    return "study.json (unreadable)";
  }
  for (const auto& [key, value] : b.items()) {
    if (!a.contains(key) || a[key] != value) return key;
  }
  return "study.json";
}

ShardSpec ParseShard(const std::string& text) {
  const char* accepted = "i/N with integers 0 <= i < N <= 100000 (e.g. $SLURM_ARRAY_TASK_ID/4)";
  const size_t slash = text.find('/');
  ShardSpec s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used_i = 0, used_n = 0;
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    s.index = std::stoi(a, &used_i);
    s.count = std::stoi(b, &used_n);
    if (used_i != a.size() || used_n != b.size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw InputError("command line", "--shard", "not a shard spec", text, accepted);
  }
  if (s.count < 1 || s.count > 100000 || s.index < 0 || s.index >= s.count) {
    throw InputError("command line", "--shard", "shard out of range", text, accepted);
  }
  return s;
}

// ----- the block engine -----------------------------------------------------

namespace {

void CheckOrCreateStudyJson(const BlockPlan& plan, const RunControl& control) {
  const fs::path path = control.out_dir / "study.json";
  const fs::path records = control.out_dir / "records";
  if (fs::exists(path)) {
    const std::string have = ReadFileToString(path);
    if (have != plan.study_json) {
      const std::string field = FirstDifference(have, plan.study_json);
      throw InputError(path.string(), field,
                       control.resume ? "resuming with a changed scenario or software version: nothing was overwritten"
                                      : "the output directory holds another study: nothing was overwritten",
                       "differs", "the same study file and starsim version, or another -o directory");
    }
    if (!control.resume) {
      throw InputError(path.string(), "--resume", "the output directory already holds this study", control.out_dir.string(),
                       "--resume to continue it, or another -o directory");
    }
    return;
  }
  if (fs::exists(records) && !fs::is_empty(records)) {
    throw InputError(records.string(), "study.json", "records without a study.json: not a starsim study directory", "missing",
                     "an empty or new -o directory");
  }
  WriteTextAtomically(path, plan.study_json);
}

// Temporary files of a killed run (core/atomic_file.h names them *.tmp-PID).
void RemoveStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir)) return;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().filename().string().find(".tmp-") != std::string::npos) fs::remove(entry.path(), ec);
  }
}

}  // namespace

StudyOutcome RunBlocks(const BlockPlan& plan, const RunControl& control) {
  const auto start = std::chrono::steady_clock::now();
  EnsureWritableDirectory(control.out_dir);
  CheckOrCreateStudyJson(plan, control);
  EnsureWritableDirectory(control.out_dir / "records");
  RemoveStaleTemporaries(control.out_dir);
  StudyOutcome outcome;
  std::vector<int64_t> todo;
  for (int64_t b = control.shard.index; b < plan.blocks; b += control.shard.count) {
    if (plan.done(b)) {
      ++outcome.blocks_skipped;
    } else {
      todo.push_back(b);
    }
  }
  const int threads = std::max(1, std::min<int>(control.threads ? ResolveThreadCount(*control.threads) : plan.threads,
                                                 static_cast<int>(std::max<size_t>(1, todo.size()))));
  ProgressMeter meter(plan.label, static_cast<int64_t>(todo.size()), control.quiet);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= todo.size() || failed) return;
      try {
        plan.run(todo[k]);
        meter.Add(1);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  outcome.blocks_run = static_cast<int64_t>(todo.size());
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::string StudyJson(const std::string& kind, const StudyBase& base, const std::string& canonical_text) {
  nlohmann::json j;
  j["kind"] = kind;
  j["study_hash_fnv1a64"] = base.hash;
  j["software_version"] = std::string(kVersion);
  j["trials"] = base.trials;
  j["block_trials"] = base.block_trials;
  j["scenario_text"] = canonical_text;
  return j.dump(2) + "\n";
}

StudyJsonContents ReadStudyJson(const fs::path& path) {
  StudyJsonContents c;
  c.text = ReadFileToString(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(c.text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string(), "", "damaged study.json: not JSON", "byte " + std::to_string(e.byte),
                     "the study.json starsim wrote");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double's range
    throw InputError(path.string(), "", "damaged study.json: not JSON", e.what(), "the study.json starsim wrote");
  }
  const auto field = [&](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_string()) {
      throw InputError(path.string(), key, "damaged study.json: missing or not a string", "", "the study.json starsim wrote");
    }
    return j[key].get<std::string>();
  };
  c.kind = field("kind");
  c.scenario_text = field("scenario_text");
  if (c.kind != "study" && c.kind != "dataset") {
    throw InputError(path.string(), "kind", "damaged study.json: unknown kind", c.kind, "study, dataset");
  }
  return c;
}

}  // namespace starsim::studies
