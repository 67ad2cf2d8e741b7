// Detection and centroiding of a full 5 MP frame with ~100 stars on one core
// (issue 5, acceptance 5: < 30 ms). The frame is synthetic (default camera:
// GRBG, 12 bit, gain 0.5 DN/e⁻, read noise 5 e⁻, σ ≈ 1.15 px, sky + dark
// ≈ 12 e⁻/px), 100 stars of V = 3 … 7 at random positions, made once.
// Results and the machine: docs/centroiding.md, "Measured", item 5.
#include <benchmark/benchmark.h>

#include <vector>

#include "calib/detection.h"
#include "core/random.h"
#include "tests/calib/synthetic_frame.h"

namespace {

using namespace starsim;

const detector::Frame& FullFrame() {
  static const detector::Frame frame = [] {
    const optics::GaussianPsf psf(calib::testing::DefaultPsfShape());
    calib::testing::SynthCamera cam;
    cam.width_px = 2592, cam.height_px = 1944;
    cam.background_e = calib::testing::DefaultBackgroundElectrons();
    const CounterRng rng(5, Stream::kScenarioSampling);
    std::vector<calib::testing::SynthStar> stars;
    for (int i = 0; i < 100; ++i) {
      DrawSequence d = rng.At(0, 0, static_cast<uint64_t>(i));
      stars.push_back({10 + d.Uniform() * 2572, 10 + d.Uniform() * 1924, calib::testing::DefaultStarElectrons(3 + 4 * d.Uniform())});
    }
    return calib::testing::MakeFrame(psf, cam, stars, 5, 0);
  }();
  return frame;
}

void BM_DetectStars(benchmark::State& state) {
  const detector::Frame& f = FullFrame();
  size_t n = 0;
  for (auto _ : state) {
    const calib::DetectionResult r = calib::DetectStars(f, calib::DetectionOptions{});
    n = r.stars.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["stars"] = static_cast<double>(n);
}
BENCHMARK(BM_DetectStars)->Unit(benchmark::kMillisecond);

void BM_DetectAndCentroid(benchmark::State& state) {
  const detector::Frame& f = FullFrame();
  calib::MeasureOptions o;
  o.centroid.method = static_cast<calib::CentroidMethod>(state.range(0));
  size_t n = 0;
  for (auto _ : state) {
    const calib::MeasureResult r = calib::MeasureStars(f, o);
    n = r.stars.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["stars"] = static_cast<double>(n);
  state.SetLabel(std::string(calib::CentroidMethodName(o.centroid.method)));
}
BENCHMARK(BM_DetectAndCentroid)
    ->Arg(static_cast<int>(calib::CentroidMethod::kCog))
    ->Arg(static_cast<int>(calib::CentroidMethod::kIwcog))
    ->Arg(static_cast<int>(calib::CentroidMethod::kGaussLsq))
    ->Arg(static_cast<int>(calib::CentroidMethod::kGaussMl))
    ->Unit(benchmark::kMillisecond);

// The ML fit alone on the frame's 97 stamps, built-in LM (0) against Ceres (1).
void BM_MlFitOnly(benchmark::State& state) {
  const detector::Frame& f = FullFrame();
  std::vector<calib::Stamp> stamps;
  for (const calib::Detection& d : calib::DetectStars(f, calib::DetectionOptions{}).stars) {
    stamps.push_back(calib::ExtractStamp(f, d.peak_x, d.peak_y, calib::StampOptions{}));
  }
  calib::CentroidOptions o;
  o.solver = state.range(0) ? calib::FitSolver::kCeres : calib::FitSolver::kNative;
  for (auto _ : state) {
    for (const calib::Stamp& st : stamps) benchmark::DoNotOptimize(calib::EstimateCentroid(st, o).x_px);
  }
  state.counters["stars"] = static_cast<double>(stamps.size());
  state.SetLabel(state.range(0) ? "ceres" : "native");
}
BENCHMARK(BM_MlFitOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ThesisPipeline(benchmark::State& state) {
  const detector::Frame& f = FullFrame();
  for (auto _ : state) benchmark::DoNotOptimize(calib::ThesisDetectAndCentroid(f, calib::ThesisOptions{}).size());
}
BENCHMARK(BM_ThesisPipeline)->Unit(benchmark::kMillisecond);

}  // namespace

// main(): bench/bench_main.cc
