// Speed of the lens survey (docs/lens_survey.md, issue 9): acceptance 3 is
// "all 756 PSF fits and the 13-parameter model <= 120 s on 2 cores".
//  * BM_RenderLensStamp: one noiseless polychromatic stamp (9 wavelength nodes);
//  * BM_FitBvn: one measured PSF fit (eq. 4.4-4.7, Ceres);
//  * BM_PredictMeasurement: the model's prediction of one image (2 stamps + 2 fits);
//  * BM_LensSurveyFit: the whole fit (PSF fits + model) of a 756-image survey
//    rendered once, on 1 and 2 threads.
//
//   build/bench/lens_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <algorithm>

#include <benchmark/benchmark.h>

#include "calib/lens_calibration.h"
#include "calib/psf_survey.h"
#include "core/parallel.h"
#include "scenarios/lens_survey.h"
#include "sim/lens_rig.h"

namespace {

using namespace starsim;

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

struct Fixture {
  scenarios::LensSurveyScenario sc;
  std::vector<sim::LensRigImage> images;
  calib::LensSurveyOptics optics;
  calib::LensParams truth;
  Fixture() : sc(scenarios::ParseLensSurveyScenario("kind: lens-survey\n", "<lens_bench>")) {  // the YAML defaults
    const sim::LensRig rig(sc.rig);
    images = rig.RenderAll();
    optics = scenarios::OpticsForRig(rig);
    truth = scenarios::TruthOfRig(sc.rig);
  }
  calib::SurveyRecord Measure(int i) const {
    const auto& j = images[i].commanded;
    return calib::MeasurePsf(images[i].frame, images[i].name, calib::PlatformAngles{j.roll_rad, j.pitch_rad, j.yaw_rad}, sc.survey);
  }
};

const Fixture& Survey() {
  static const Fixture f;
  return f;
}

// An image in the outer field (larger PSF) that is on the sensor.
int OuterImage() {
  const Fixture& f = Survey();
  for (int i = static_cast<int>(f.images.size()) / 2; i < static_cast<int>(f.images.size()); ++i) {
    if (f.Measure(i).status == calib::SurveyStatus::kOk) return i;
  }
  return 0;
}

void BM_RenderLensStamp(benchmark::State& state) {
  const Fixture& f = Survey();
  const calib::SurveyRecord r = f.Measure(OuterImage());
  const calib::ChiefRay c = calib::PredictChiefRay(f.optics, f.truth, *r.angles);
  const calib::LocalWavefront w = calib::LocalWavefrontOf(f.truth, c);
  calib::WindowPixels px;
  for (auto _ : state) {
    calib::RenderLensStamp(f.optics, w, c.h, c.azimuth_rad, c.x_px, c.y_px, r.window, &px);
    benchmark::DoNotOptimize(px.signal_e.data());
  }
}
BENCHMARK(BM_RenderLensStamp)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);

void BM_FitBvn(benchmark::State& state) {
  const Fixture& f = Survey();
  const int i = OuterImage();
  for (auto _ : state) benchmark::DoNotOptimize(f.Measure(i).fit.x_px);
}
BENCHMARK(BM_FitBvn)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);

void BM_PredictMeasurement(benchmark::State& state) {
  const Fixture& f = Survey();
  const calib::SurveyRecord r = f.Measure(OuterImage());
  for (auto _ : state) benchmark::DoNotOptimize(calib::PredictMeasurement(f.optics, f.truth, *r.angles, r.window, r.fit)(0));
}
BENCHMARK(BM_PredictMeasurement)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", Min);

// Acceptance 3: the PSF fits of all 756 images plus the 13-parameter model.
void BM_LensSurveyFit(benchmark::State& state) {
  const Fixture& f = Survey();
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<calib::SurveyRecord> records(f.images.size());
    ParallelFor(static_cast<int64_t>(records.size()), threads, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) records[i] = f.Measure(static_cast<int>(i));
    });
    calib::LensCalibrationOptions o = f.sc.fit;
    o.threads = threads;
    const calib::LensCalibrationResult res = calib::FitLensModel(f.optics, &records, o);
    benchmark::DoNotOptimize(res.chi2);
    state.counters["iterations"] = res.iterations;
  }
}
BENCHMARK(BM_LensSurveyFit)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->ComputeStatistics("min", Min);

}  // namespace
