// Speed of the Seidel Fourier-optics PSF (docs/lens_model.md, issue 3):
//  * the PSF table of the default (thesis-prototype) lens: must build < 1 s;
//  * one star's stamp: must render < 20 µs;
//  * the default sky frame with the Seidel PSF: ≤ 1.5× the Gaussian one.
//
//   build/bench/psf_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>

#include <benchmark/benchmark.h>


#include "optics/seidel.h"
#include "scenarios/run_sky.h"
#include "scenarios/scenario.h"

namespace {

using namespace starsim;

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void BM_SeidelTableBuild(benchmark::State& state) {
  const optics::Camera camera(optics::CameraParams{});
  optics::SeidelPsfOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    optics::SeidelPsf psf(optics::SeidelLens::ThesisPrototype(), camera, starsim::QuantumEfficiency::Default(), options);
    benchmark::DoNotOptimize(&psf);
  }
}
BENCHMARK(BM_SeidelTableBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", Min);

// One stamp per iteration, stars spread over the field and the sub-pixel phase.
void BM_SeidelStamp(benchmark::State& state) {
  const optics::Camera camera(optics::CameraParams{});
  static const optics::SeidelPsf psf(optics::SeidelLens::ThesisPrototype(), camera, starsim::QuantumEfficiency::Default());
  const int channel = static_cast<int>(state.range(0));
  int64_t k = 0;
  for (auto _ : state) {
    const double x = 20.0 + static_cast<double>(k * 977 % 2550) + 0.37 * static_cast<double>(k % 3);
    const double y = 20.0 + static_cast<double>(k * 613 % 1900) + 0.29 * static_cast<double>(k % 5);
    auto st = psf.RenderStar(x, y, channel, 0.65);
    benchmark::DoNotOptimize(st.fraction.data());
    ++k;
  }
  state.counters["window_px"] = 2 * psf.info().window_half_px[channel] + 1;
}
BENCHMARK(BM_SeidelStamp)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);

void BM_GaussianStamp(benchmark::State& state) {
  const optics::GaussianPsf psf({optics::BivariateNormal{1.2, 1.2, 0.0}, optics::BivariateNormal{1.15, 1.15, 0.0},
                                 optics::BivariateNormal{1.1, 1.1, 0.0}});
  int64_t k = 0;
  for (auto _ : state) {
    auto st = psf.Render(20.37 + static_cast<double>(k * 977 % 2550), 20.29 + static_cast<double>(k * 613 % 1900), 1);
    benchmark::DoNotOptimize(st.fraction.data());
    ++k;
  }
}
BENCHMARK(BM_GaussianStamp)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);

// The default frame (render + detector chain, no I/O) with either PSF; the
// table is built once, outside the timing, as in `starsim render`.
void BM_DefaultFrame(benchmark::State& state) {
  auto sc = scenarios::DefaultSkyScenario();
  if (state.range(0) == 0) {
    sc.psf = scenarios::PsfSpec{};  // gaussian, 20 µm defocus: the previous default
    state.SetLabel("gaussian");
  } else {
    sc.psf.model = "seidel";
    state.SetLabel("seidel");
  }
  sc.threads = static_cast<int>(state.range(1));
  const scenarios::SkyPipeline pipeline(sc);
  uint64_t frame = 0;
  for (auto _ : state) {
    auto f = pipeline.RenderFrame(frame++);
    benchmark::DoNotOptimize(f.frame.dn.data.data());
  }
}
BENCHMARK(BM_DefaultFrame)
    ->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", Min);

}  // namespace

// main(): bench/bench_main.cc
