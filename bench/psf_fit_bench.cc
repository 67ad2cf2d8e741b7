// PSF-matched centroiding speed (issue 21, acceptance 6: a fit of 100 stars
// ≤ 10 ms on one core). 100 synthetic Seidel stamps (9 × 9 px, GRBG, SNR
// 20–500 over the field, made once); each iteration fits all 100 with the
// true model: BM_PsfFit100 with the stars' local ePSFs built once (a
// catalogue of known stars), BM_PsfFit100WithModel building each star's
// LocalEpsf inside the timing too. Results: docs/centroiding.md.
//
//   build/bench/psf_fit_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "calib/psf_fit.h"
#include "optics/seidel.h"
#include "tests/calib/synthetic_psf_stamp.h"

namespace {

using namespace starsim;

struct Case {
  calib::Stamp stamp;
  double x0, y0;  // the fit's start (truth + (0.2, −0.15) px)
  optics::SampledEpsf model;
};

const optics::SeidelPsf& Psf() {
  static const optics::SeidelPsf psf = [] {
    const optics::SeidelLens lens = optics::SeidelLens::ThesisPrototype();
    optics::CameraParams p;
    p.distortion = optics::DistortionWithSeidelW311(p, lens.w.w311_m, "bench");
    return optics::SeidelPsf(lens, optics::Camera(p), starsim::QuantumEfficiency::Default());
  }();
  return psf;
}

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> out;
    const CounterRng rng(6, Stream::kScenarioSampling);
    for (int i = 0; i < 100; ++i) {
      DrawSequence d = rng.At(0, 0, static_cast<uint64_t>(i));
      const double x = 10 + d.Uniform() * 2572, y = 10 + d.Uniform() * 1924, snr = 20 * std::pow(25.0, d.Uniform());
      const double total = calib::testing::TotalForSnr(Psf(), x, y, snr);
      Case c{calib::testing::Noisy(calib::testing::MeanStamp(Psf(), x, y, total, 4), static_cast<uint64_t>(i)), x + 0.2,
             y - 0.15, {}};
      c.model = Psf().LocalEpsf(c.x0, c.y0, calib::testing::kBv, 5.0);
      out.push_back(std::move(c));
    }
    return out;
  }();
  return cases;
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void BM_PsfFit100(benchmark::State& state) {
  const std::vector<Case>& cases = Cases();
  for (auto _ : state) {
    for (const Case& c : cases) {
      const calib::PsfFitResult r = calib::FitPsf(c.stamp, c.model, c.x0, c.y0);
      benchmark::DoNotOptimize(r.x_px);
    }
  }
}
BENCHMARK(BM_PsfFit100)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

void BM_PsfFit100WithModel(benchmark::State& state) {
  const std::vector<Case>& cases = Cases();
  for (auto _ : state) {
    for (const Case& c : cases) {
      const optics::SampledEpsf model = Psf().LocalEpsf(c.x0, c.y0, calib::testing::kBv, 5.0);
      const calib::PsfFitResult r = calib::FitPsf(c.stamp, model, c.x0, c.y0);
      benchmark::DoNotOptimize(r.x_px);
    }
  }
}
BENCHMARK(BM_PsfFit100WithModel)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

}  // namespace

// main(): bench/bench_main.cc
