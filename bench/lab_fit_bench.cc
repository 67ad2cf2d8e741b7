// Lab-parameter fit speed (issue 7, acceptance 4): the thesis's 14-parameter
// model fitted by eq. 2.36 to the 300 points of the 20 x 15 grid (Table 2.2)
// from a coarse guess (tape-measure lengths, angles to ~1°, OA at the
// detector centre, K = 0), with Gaussian centroid noise of 0.03 px; with and
// without the covariance / identifiability analysis, and the extended
// 17-parameter model for comparison.
//
//   build/bench/lab_fit_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=false
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "calib/lab_calibration.h"
#include "core/random.h"
#include "core/units.h"

namespace {

using namespace starsim::calib;
using starsim::kRadPerDeg;

struct Problem {
  LabModelConstants c;
  std::vector<LabPoint> points;
  LabFitOptions options;
};

Problem MakeProblem(LabModelKind kind) {
  Problem p;
  const LabFitParams truth = CombineLabParams(ExampleLabParams());
  const starsim::CounterRng rng(1, 77);
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i < 20; ++i) {
      LabPoint pt;
      pt.projector_px = Eigen::Vector2d(1024 * (0.1 + 0.8 * i / 19.0), 768 * (0.1 + 0.8 * j / 14.0));
      PredictSensorPx(LabModelKind::kThesis, truth, p.c, pt.projector_px, &pt.sensor_px);
      auto d = rng.At(0, 0, static_cast<uint64_t>(j * 20 + i));
      pt.sensor_px += 0.03 * Eigen::Vector2d(d.Normal(), d.Normal());
      p.points.push_back(pt);
    }
  }
  LabFitOptions& o = p.options;
  o.model = kind;
  o.initial = truth;
  o.initial[kSPx] = 0.16;
  o.initial[kSPy] = 0.06;
  o.initial[kSPz] = 0.03;
  o.initial[kPhiS] = 2.0 * kRadPerDeg;
  o.initial[kThetaS] = -6.0 * kRadPerDeg;
  o.initial[kPsiS] = 1.0 * kRadPerDeg;
  o.initial[kPhiPl] = 3.0 * kRadPerDeg;
  o.initial[kThetaPl] = -2.0 * kRadPerDeg;
  o.initial[kOAx] = 1296.0;
  o.initial[kOAy] = 972.0;
  o.initial[kK] = 0.0;
  o.centroid_sigma_px = 0.03;
  SetDefaultLabBounds(p.c, &o);
  return p;
}

void BM_LabFit300(benchmark::State& state) {
  Problem p = MakeProblem(state.range(0) ? LabModelKind::kExtended : LabModelKind::kThesis);
  p.options.compute_covariance = state.range(1) != 0;
  int iterations = 0;
  for (auto _ : state) {
    const LabFitResult r = FitLabModel(p.points, p.c, p.options);
    benchmark::DoNotOptimize(r.params.data());
    iterations = r.iterations;
    if (!r.converged) state.SkipWithError("fit did not converge");
  }
  state.counters["lm_iterations"] = iterations;
}
// Args: {extended model, covariance + identifiability}.
BENCHMARK(BM_LabFit300)->Args({0, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// main(): bench/bench_main.cc
