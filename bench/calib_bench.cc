// The detector calibration of Dzamba (2009) chapter 3 on full 5 MP frames
// (issue: detector calibration, acceptance 4), per stage, on 1 and 2 threads:
//
//   BM_DarkAdd              one dark frame into the dark reference (eq. 3.4)
//   BM_FpnAddConfiguration  one card position of n2 = 4 flats: eq. 3.5, 3.8, 3.10
//   BM_FpnFinish            eq. 3.9–3.13 over 56 positions, and the section 3.4.1 check
//
// The thesis set (100 darks, 56 × 4 flats) costs 100 DarkAdd + 56
// AddConfiguration + one Finish; frames stream, so memory is the 56 stored
// slope and window-mean images (4 bytes per pixel per position, 1.1 GB).
//
//   build/bench/calib_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "calib/dark_fpn.h"
#include "detector/detector_model.h"
#include "detector/frame_sources.h"
#include "scenarios/scenario.h"

namespace {

using starsim::detector::Frame;

constexpr int kWidth = 2592, kHeight = 1944, kFramesPerPosition = 4, kPositions = 56;

struct Data {
  starsim::detector::DetectorModel det{starsim::scenarios::DefaultSkyScenario().detector};
  Frame dark;
  std::vector<Frame> flats;
  std::unique_ptr<starsim::calib::DarkReference> reference;
  Data() {
    starsim::detector::ExposureRequest r;
    r.exposure_s = 1.0;
    r.seed = 3;
    r.sensor_width_px = kWidth, r.sensor_height_px = kHeight;
    starsim::calib::DarkReferenceBuilder builder;
    for (int k = 0; k < 2; ++k) {
      r.frame = k;
      dark = det.ExposeDark(kWidth, kHeight, r);
      builder.Add(dark);
    }
    reference = std::make_unique<starsim::calib::DarkReference>(builder.Finish());
    const starsim::detector::FlatIllumination card{2500.0, {0.8, 1.0, 0.6}, 0.3, -0.2, -0.3, {{0.03, 400, 0.5, 0}}};
    for (int k = 0; k < kFramesPerPosition; ++k) {
      r.frame = 100 + k;
      flats.push_back(starsim::detector::ExposeFlat(det, card, kWidth, kHeight, r));
    }
  }
  static const Data& Get() {
    static const Data data;
    return data;
  }
};

starsim::calib::FpnOptions Options(int threads) {
  starsim::calib::FpnOptions o;
  o.threads = threads;
  o.min_illumination_change = 0;  // one card image stands for every position here
  return o;
}

void BM_DarkAdd(benchmark::State& state) {
  const Data& d = Data::Get();
  starsim::calib::DarkReferenceBuilder builder;
  for (auto _ : state) builder.Add(d.dark);
}
BENCHMARK(BM_DarkAdd)->Unit(benchmark::kMillisecond);

void BM_FpnAddConfiguration(benchmark::State& state) {
  const Data& d = Data::Get();
  for (auto _ : state) {
    starsim::calib::FpnEstimator fpn(*d.reference, Options(static_cast<int>(state.range(0))));
    fpn.AddConfiguration(d.flats);
    benchmark::DoNotOptimize(fpn.configurations());
  }
}
BENCHMARK(BM_FpnAddConfiguration)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FpnFinish(benchmark::State& state) {
  const Data& d = Data::Get();
  starsim::calib::FpnEstimator fpn(*d.reference, Options(static_cast<int>(state.range(0))));
  for (int i = 0; i < kPositions; ++i) fpn.AddConfiguration(d.flats);
  for (auto _ : state) {
    const starsim::Image<float> k_hat = fpn.Finish();
    benchmark::DoNotOptimize(fpn.CheckIllumination(k_hat).sigma_bar);
  }
}
BENCHMARK(BM_FpnFinish)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
