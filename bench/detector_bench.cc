// The detector noise chain against its floor (issue: Bayer CMOS detector,
// acceptance 4), side by side in one run, on one core:
//
//   BM_FloorKernel       one vectorised Philox4x32 draw and one Gaussian per
//                        pixel, written to 16 bits (the least any exact noise
//                        stage must do)
//   BM_FullChain         a 5 MP frame with exact Poisson shot + dark noise,
//                        Gaussian read + reset (CDS off) noise, PRNU, DSNU,
//                        hot pixels, column FPN, 1/f row/column noise, ADC;
//                        light = the default sky frame's (sky + dark ≈ 11–14 e⁻,
//                        stars) or a uniform flat at 1000 e⁻ (PTRS path)
//   BM_StdPoissonChain   the same physics built on std::poisson_distribution
//                        and std::normal_distribution (the naive reference)
//
//   build/bench/detector_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>


#include <cmath>
#include <random>

#include "core/batch_random.h"
#include "detector/detector_model.h"
#include "scenarios/run_sky.h"
#include "scenarios/scenario.h"

namespace {

using starsim::Image;
using starsim::detector::DetectorModel;
using starsim::detector::DetectorParams;
using starsim::detector::ExposureRequest;

constexpr int kWidth = 2592, kHeight = 1944;

ExposureRequest OneCoreRequest() {
  ExposureRequest r;
  r.exposure_s = 1.0;
  r.seed = 7;
  r.sensor_width_px = kWidth;
  r.sensor_height_px = kHeight;
  r.threads = 1;
  return r;
}

DetectorParams FullNoiseParams() {
  DetectorParams p = starsim::scenarios::DefaultSkyScenario().detector;
  p.correlated_double_sampling = false;  // reset noise on
  p.row_noise_e = 0.5;
  p.column_noise_e = 0.3;
  p.column_fpn_e = 0.5;
  return p;
}

void BM_FloorKernel(benchmark::State& state) {
  const starsim::ZigguratNormal& zig = starsim::ZigguratNormal::Get();
  const starsim::CounterRng fallback_rng(7, starsim::Stream::kReadNoise);
  Image<uint16_t> out(kWidth, kHeight);
  starsim::PhiloxWords words;
  uint64_t frame = 0;
  for (auto _ : state) {
    for (int y = 0; y < kHeight; ++y) {
      const uint64_t row = static_cast<uint64_t>(y) * kWidth;
      starsim::Philox4x32Rows(7, 6, 0, frame, row, kWidth, &words);
      uint16_t* dst = out.data.data() + row;
      for (int x = 0; x < kWidth; ++x) {
        starsim::LazyDrawSequence fb(fallback_rng, 0, frame, row + x);
        const double dn = 100.0 + 5.0 * zig.Sample(words.w2[x], fb);
        dst[x] = static_cast<uint16_t>(std::clamp(std::nearbyint(dn), 0.0, 4095.0));
      }
    }
    ++frame;
    benchmark::DoNotOptimize(out.data.data());
  }
}
BENCHMARK(BM_FloorKernel)->Unit(benchmark::kMillisecond)->UseRealTime();

// The default sky frame's expected light (stars + sky), without dark current.
const Image<float>& SkyLight() {
  static const Image<float> light = [] {
    const auto sc = starsim::scenarios::DefaultSkyScenario();
    const starsim::scenarios::SkyPipeline pipeline(sc);
    auto f = pipeline.RenderFrame(0);
    Image<float> l = f.expected_e;
    const float dark = static_cast<float>(DetectorModel(sc.detector).DarkElectrons(sc.exposure_s));
    for (float& v : l.data) v = std::max(0.0f, v - dark);
    return l;
  }();
  return light;
}

void BM_FullChain(benchmark::State& state) {
  const DetectorModel det(FullNoiseParams());
  const bool flat = state.range(0) == 1;
  const Image<float> flat_light(kWidth, kHeight, 1000.0f);
  const Image<float>& light = flat ? flat_light : SkyLight();
  ExposureRequest r = OneCoreRequest();
  det.Pattern(kWidth, kHeight);  // the fixed maps are built once per sensor, not per frame
  starsim::detector::Frame f;     // one buffer for every frame, like the floor kernel's
  for (auto _ : state) {
    det.ExposeInto(light, r, &f);
    ++r.frame;
    benchmark::DoNotOptimize(f.dn.data.data());
  }
  state.SetLabel(flat ? "flat 1000 e-" : "default sky light");
}
BENCHMARK(BM_FullChain)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StdPoissonChain(benchmark::State& state) {
  const DetectorModel det(FullNoiseParams());
  const DetectorParams& p = det.params();
  const auto& fp = det.Pattern(kWidth, kHeight);
  const Image<float>& light = SkyLight();
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;
  Image<uint16_t> out(kWidth, kHeight);
  const double sigma = std::hypot(p.read_noise_e, p.ResetNoiseE(p.temperature_c));
  for (auto _ : state) {
    for (size_t i = 0; i < light.data.size(); ++i) {
      const double mean = fp.prnu_gain.data[i] * light.data[i] + fp.dark_e_per_s.data[i] * 1.0;
      std::poisson_distribution<int> poisson(mean);
      const double n = std::min<double>(poisson(gen), p.full_well_e);
      const double dn = p.black_level_dn + p.gain_dn_per_e * (n + sigma * normal(gen));
      out.data[i] = static_cast<uint16_t>(std::clamp(std::nearbyint(dn), 0.0, 4095.0));
    }
    benchmark::DoNotOptimize(out.data.data());
  }
}
BENCHMARK(BM_StdPoissonChain)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

// main(): bench/bench_main.cc
