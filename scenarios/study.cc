#include "scenarios/study.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "scenarios/dataset.h"
#include "scenarios/pipeline_cache.h"
#include "scenarios/study_report.h"
#include "scenarios/version.h"

namespace starsim::scenarios {
namespace fs = std::filesystem;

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

// ----- progress -------------------------------------------------------------

struct ProgressMeter::State {
  std::string label;
  int64_t total = 0, done = 0;
  bool quiet = false, tty = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last_line = start;
  int last_decile = -1;
  std::mutex mutex;
};

ProgressMeter::ProgressMeter(std::string label, int64_t total, bool quiet) : s_(std::make_shared<State>()) {
  s_->label = std::move(label);
  s_->total = total;
  s_->quiet = quiet;
  s_->tty = ::isatty(STDERR_FILENO) != 0;
}

void ProgressMeter::Add(int64_t n) {
  std::lock_guard<std::mutex> lock(s_->mutex);
  State& s = *s_;
  s.done += n;
  if (s.quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - s.start).count();
  const double rate = elapsed > 0 ? static_cast<double>(s.done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(s.total - s.done) / rate : 0.0;
  if (s.tty) {
    const int width = 30, filled = s.total > 0 ? static_cast<int>(width * s.done / s.total) : width;
    std::fprintf(stderr, "\r%s [%s%s] %lld/%lld  %.1f/s  ETA %.0f s ", s.label.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), static_cast<long long>(s.done), static_cast<long long>(s.total), rate, eta);
    if (s.done >= s.total) std::fputc('\n', stderr);
    return;
  }
  const int decile = s.total > 0 ? static_cast<int>(10 * s.done / s.total) : 10;
  if (decile != s.last_decile || std::chrono::duration<double>(now - s.last_line).count() > 30 || s.done >= s.total) {
    s.last_decile = decile;
    s.last_line = now;
    std::fprintf(stderr, "progress: %s %lld/%lld (%.1f/s, ETA %.0f s)\n", s.label.c_str(), static_cast<long long>(s.done),
                 static_cast<long long>(s.total), rate, eta);
  }
}

// ----- the block engine -----------------------------------------------------

namespace {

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

// ----- the centroid study ---------------------------------------------------

namespace {

CentroidMeasure ParseMeasure(Section m) {
  CentroidMeasure out;
  m.Choice("type", "centroid", {"centroid"});
  out.stamp_mode = m.Choice("stamp_mode", "true", {"true", "false"}) == "true";
  out.mag_limit = m.Number("mag_limit", out.mag_limit, -2.0, 30.0);
  out.window_px = static_cast<int>(m.Integer("window_px", out.window_px, 16, 256));
  if (out.window_px % 2) throw InputError(m.file(), "measure.window_px", "must be even (the Bayer phase)", std::to_string(out.window_px), "an even number in [16, 256]");
  out.method = *calib::ParseCentroidMethod(m.Choice("method", "ml", {"thesis", "cog", "iwcog", "lsq", "ml"}));
  out.bayer = *calib::ParseBayerMode(m.Choice("bayer", "per-channel", {"per-channel", "green", "bin2x2"}));
  m.RejectUnknown({"type", "stamp_mode", "mag_limit", "window_px", "method", "bayer"});
  return out;
}

std::string Fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

fs::path BlockPath(const fs::path& dir, int64_t block, const char* suffix) {
  char name[48];
  std::snprintf(name, sizeof name, "block_%08lld.%s", static_cast<long long>(block), suffix);
  return dir / "records" / name;
}

// The brightest pixel within 2 px of the true centroid (window coordinates).
void PeakNear(const detector::Frame& f, double x, double y, int* px, int* py) {
  int best = -1;
  const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
  for (int j = cy - 2; j <= cy + 2; ++j) {
    for (int i = cx - 2; i <= cx + 2; ++i) {
      if (i < 0 || j < 0 || i >= f.width() || j >= f.height()) continue;
      if (f.dn.at(i, j) > best) best = f.dn.at(i, j), *px = i, *py = j;
    }
  }
}

detector::Frame Cut(const detector::Frame& full, const sim::Window& w) {
  detector::Frame out;
  out.meta = full.meta;
  out.meta.origin_x_px = w.x0_px;
  out.meta.origin_y_px = w.y0_px;
  out.dn = Image<uint16_t>(w.width_px, w.height_px);
  for (int y = 0; y < w.height_px; ++y)
    for (int x = 0; x < w.width_px; ++x) out.dn.at(x, y) = full.dn.at(w.x0_px + x, w.y0_px + y);
  return out;
}

struct TrialRows {
  std::string trial_row, star_rows;
};

TrialRows RunCentroidTrial(const StudyScenario& study, PipelineCache& cache, int64_t trial) {
  const TrialPoint point = study.base.Trial(trial);
  const std::unique_ptr<SkyPipeline> pipe = cache.Make(point.scenario);
  const CentroidMeasure& m = study.measure;
  const sim::SkyScene scene = pipe->scene();
  const int w_px = pipe->camera().params().width_px, h_px = pipe->camera().params().height_px;
  // The measured stars and their windows (even origins: the Bayer phase).
  std::vector<sim::StarTruth> measured;
  std::vector<sim::Window> windows;
  for (const sim::StarTruth& t : pipe->renderer().ProjectStars(scene, 0.0)) {
    if (pipe->catalog().stars[t.star_index].v_mag > m.mag_limit) continue;
    const int x0 = 2 * static_cast<int>(std::floor(0.5 * (t.x_px - 0.5 * m.window_px)));
    const int y0 = 2 * static_cast<int>(std::floor(0.5 * (t.y_px - 0.5 * m.window_px)));
    if (x0 < 0 || y0 < 0 || x0 + m.window_px > w_px || y0 + m.window_px > h_px) continue;
    measured.push_back(t);
    windows.push_back({x0, y0, m.window_px, m.window_px});
  }
  sim::RenderRequest request;
  request.seed = study.base.seed;
  request.trial = static_cast<uint64_t>(trial);
  request.threads = 1;  // the trials are the parallel unit
  std::vector<sim::SkyFrame> frames;
  if (m.stamp_mode) {
    frames = pipe->renderer().RenderWindows(scene, request, windows);
  } else {
    const sim::SkyFrame full = pipe->renderer().Render(scene, request);
    for (const sim::Window& w : windows) {
      sim::SkyFrame f;
      f.frame = Cut(full.frame, w);
      f.stars = full.stars;
      frames.push_back(std::move(f));
    }
  }
  calib::StampOptions stamp_options;
  stamp_options.mode = m.bayer;
  stamp_options.noise.read_noise_e = point.scenario.detector.read_noise_e;
  calib::CentroidOptions centroid_options;
  centroid_options.method = m.method;
  TrialRows rows;
  int ok = 0;
  double sum_r2 = 0;
  const std::string prefix = std::to_string(trial) + "," + std::to_string(point.config) + ",";
  for (size_t k = 0; k < measured.size(); ++k) {
    const sim::SkyFrame& f = frames[k];
    // The truth: the centroid of the light rendered, from the frame's own list.
    const sim::StarTruth* truth = nullptr;
    for (const auto& s : f.stars) if (s.star_index == measured[k].star_index) truth = &s;
    if (!truth || !std::isfinite(truth->centroid_x_px)) continue;
    int px = 0, py = 0;
    PeakNear(f.frame, truth->centroid_x_px - windows[k].x0_px, truth->centroid_y_px - windows[k].y0_px, &px, &py);
    calib::CentroidEstimate est;
    try {
      est = calib::EstimateCentroid(calib::ExtractStamp(f.frame, px, py, stamp_options), centroid_options);
    } catch (const InputError&) {
      est.ok = false;  // e.g. a window too close to the edge for the annulus: counted as not fitted
    }
    const sim::Star& star = pipe->catalog().stars[truth->star_index];
    const double dx = est.x_px - truth->centroid_x_px, dy = est.y_px - truth->centroid_y_px;
    const bool good = est.ok && std::isfinite(dx) && std::isfinite(dy);
    if (good) ++ok, sum_r2 += dx * dx + dy * dy;
    rows.star_rows += prefix + std::to_string(star.id) + "," + Fmt(star.v_mag) + "," + Fmt(star.b_v) + "," +
                      Fmt(truth->expected_e[0] + truth->expected_e[1] + truth->expected_e[2]) + "," +
                      Fmt(truth->centroid_x_px) + "," + Fmt(truth->centroid_y_px) + "," + Fmt(est.x_px) + "," +
                      Fmt(est.y_px) + "," + Fmt(dx) + "," + Fmt(dy) + "," + Fmt(std::sqrt(est.cov_px2(0, 0))) + "," +
                      Fmt(std::sqrt(est.cov_px2(1, 1))) + "," + (good ? "1" : "0") + "\n";
  }
  rows.trial_row = prefix;
  for (const auto& c : point.columns) rows.trial_row += c + ",";
  rows.trial_row += std::to_string(measured.size()) + "," + std::to_string(ok) + "," +
                    Fmt(ok ? std::sqrt(sum_r2 / ok) : std::nan("")) + "\n";
  return rows;
}

}  // namespace

StudyScenario ParseStudyScenario(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = LoadScenarioYaml(yaml_text, source);
  Section top(root, "", source);
  top.Choice("kind", "study", {"study"});
  StudyScenario s;
  s.base = ParseStudyBase(top, root, source, "study", 100000000);
  s.measure = ParseMeasure(top.Child("measure"));
  top.RejectUnknown({"kind", "seed", "trials", "block_trials", "threads", "base", "sweep", "measure"});
  s.canonical_text = s.base.canonical_text;
  return s;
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

StudyOutcome RunStudy(const StudyScenario& study, const RunControl& control) {
  const StudyBase& b = study.base;
  PipelineCache cache;
  BlockPlan plan;
  plan.kind = "study";
  plan.study_json = StudyJson("study", b, study.canonical_text);
  plan.blocks = (b.trials + b.block_trials - 1) / b.block_trials;
  plan.threads = ResolveThreadCount(b.threads);
  plan.label = "study blocks";
  plan.done = [&](int64_t block) { return fs::exists(BlockPath(control.out_dir, block, "trials.csv")); };
  plan.run = [&](int64_t block) {
    std::string trials, stars;
    const int64_t first = block * b.block_trials, last = std::min(b.trials, first + b.block_trials);
    for (int64_t t = first; t < last; ++t) {
      const TrialRows rows = RunCentroidTrial(study, cache, t);
      trials += rows.trial_row;
      stars += rows.star_rows;
    }
    WriteTextAtomically(BlockPath(control.out_dir, block, "stars.csv"), stars);
    WriteTextAtomically(BlockPath(control.out_dir, block, "trials.csv"), trials);  // the completion record
  };
  StudyOutcome outcome = RunBlocks(plan, control);
  if (control.shard.count == 1) {
    FinalizeStudy(study, {control.out_dir}, control.out_dir);
    outcome.finalized = true;
  }
  return outcome;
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

void MergeShards(const std::vector<fs::path>& dirs, const fs::path& out_dir) {
  if (dirs.empty()) throw InputError("command line", "SHARD_DIR", "no shard directories given", "", "one or more directories");
  std::optional<StudyJsonContents> study;
  for (const fs::path& d : dirs) {
    const fs::path p = d / "study.json";
    if (!fs::exists(p)) throw InputError(p.string(), "study.json", "not a study or dataset output directory", "missing", "a directory written by starsim run --shard");
    if (!study) {
      study = ReadStudyJson(p);
    } else if (const std::string text = ReadFileToString(p); text != study->text) {
      throw InputError(p.string(), FirstDifference(text, study->text), "the shards are of different studies or software versions",
                       "differs from " + (dirs[0] / "study.json").string(), "shards of one study file, run by one starsim version");
    }
  }
  const std::string& first = study->text;
  const std::string source = (dirs[0] / "study.json").string();
  EnsureWritableDirectory(out_dir);
  const fs::path out_json = out_dir / "study.json";
  if (fs::exists(out_json) && ReadFileToString(out_json) != first) {
    throw InputError(out_json.string(), "study.json", "the output directory holds another study: nothing was overwritten", "differs",
                     "an empty directory or one of the shards");
  }
  if (study->kind == "study") {
    FinalizeStudy(ParseStudyScenario(study->scenario_text, source), dirs, out_dir);
  } else {
    FinalizeDataset(ParseDatasetScenario(study->scenario_text, source), dirs, out_dir);
  }
  if (!fs::exists(out_json)) WriteTextAtomically(out_json, first);
}

}  // namespace starsim::scenarios
