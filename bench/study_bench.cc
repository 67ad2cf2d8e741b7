// Studies and datasets at scale (docs/studies.md): full-frame dataset
// generation (render + FITS + truth files; per frame, the setup apart) and
// centroid-study trials in stamp mode (setup included), on 1 and 2 threads. Issue 10 asks for ≥ 1.8× on 2
// threads for datasets.
//
//   TMPDIR=/dev/shm build/bench/study_bench --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/atomic_file.h"
#include "studies/dataset.h"
#include "studies/study.h"

namespace {

namespace fs = std::filesystem;
using namespace starsim::scenarios;
using namespace starsim::studies;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("starsim_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// The default 5 MP camera and Seidel lens, robustness options on, 8 frames.
constexpr const char* kDataset = R"(kind: dataset
seed: 11
frames: 8
base: default
formats: [fits, truth]
sweep:
  - {key: attitude, uniform_sphere: true}
dataset:
  false_stars: {planets: 1, hot_pixels: 20, cosmic_rays: 5}
  missing_fraction: 0.02
  magnitude_noise_mag: 0.05
)";

// The marginal cost of a frame: a 65-frame dataset minus a 1-frame one (the
// setup both share — catalog, PSF table, rate table — cancels), as manual
// time. Files go to $TMPDIR (TMPDIR=/dev/shm keeps the disk out of it).
void BM_DatasetFullFrames(benchmark::State& state) {
  auto run = [&](int frames) {
    std::string text = kDataset;
    text.replace(text.find("frames: 8"), 9, "frames: " + std::to_string(frames));
    const DatasetScenario ds = ParseDatasetScenario(text, "bench dataset");
    RunControl c;
    c.out_dir = FreshDir("dataset");
    c.threads = static_cast<int>(state.range(0));
    c.quiet = true;
    const auto start = std::chrono::steady_clock::now();
    RunDataset(ds, c);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fs::remove_all(c.out_dir);
    return s;
  };
  double setup_s = 0;
  for (auto _ : state) {
    setup_s = run(1);
    state.SetIterationTime((run(65) - setup_s) / 64.0);
  }
  state.counters["setup_and_first_frame_s"] = setup_s;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DatasetFullFrames)->Arg(1)->Arg(2)->Iterations(1)->Repetitions(3)->UseManualTime()->Unit(benchmark::kMillisecond);

// scenarios/study-centroid.yaml cut to 400 trials (setup included: two PSF tables).
void BM_CentroidStudyTrials(benchmark::State& state) {
  std::string text = starsim::ReadFileToString(fs::path(STARSIM_SOURCE_DIR) / "scenarios" / "study-centroid.yaml");
  text.replace(text.find("trials: 10000"), 13, "trials: 400");
  const StudyScenario study = ParseStudyScenario(text, "study-centroid.yaml");
  for (auto _ : state) {
    RunControl c;
    c.out_dir = FreshDir("study");
    c.threads = static_cast<int>(state.range(0));
    c.quiet = true;
    RunStudy(study, c);
    fs::remove_all(c.out_dir);
  }
  state.SetItemsProcessed(state.iterations() * study.base.trials);
}
BENCHMARK(BM_CentroidStudyTrials)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
