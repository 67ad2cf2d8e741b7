// Lab renderer speed (issue 6, acceptance 3): one 2592 x 1944 sensor frame
// of the default lab rig (scenarios/default_lab.yaml: flat screen, 8 x 6 BVN
// grid, screen door, thesis-radial sensor distortion) at 16 samples per
// pixel, expected electrons only (no detector noise, no file I/O), on 1 and
// 2 threads. pixel_samples_per_s counts every sensor pixel × samples (what
// the frame delivers); traced_rays_per_s counts the rays actually traced:
// one chief ray per pixel for the culling pre-pass plus the samples of the
// pixels that see the projected image (non-zero output), the culled ones
// being exactly dark.
//
//   build/bench/lab_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=false
#include <benchmark/benchmark.h>


#include "scenarios/lab_scenario.h"
#include "sim/lab_patterns.h"
#include "sim/lab_render.h"

namespace {

using starsim::scenarios::DefaultLabScenario;

void BM_LabRenderFrame(benchmark::State& state) {
  const auto sc = DefaultLabScenario();
  const starsim::sim::LabRig rig(sc.rig);
  const starsim::sim::LabRenderer renderer(rig, sc.detector);
  std::vector<starsim::sim::BvnSpot> spots;
  for (const auto& p : starsim::sim::GridPoints(1024, 768, 8, 6)) spots.push_back({p, 1.5, 0.0, 1.0});
  const auto values = starsim::sim::DrawBvnSpots(1024, 768, spots);
  starsim::sim::LabRenderRequest req;
  req.samples_per_pixel = static_cast<int>(state.range(1));
  req.threads = static_cast<int>(state.range(0));
  double lit_pixels = 0;
  for (auto _ : state) {
    auto e = renderer.RenderElectrons(values, req);
    benchmark::DoNotOptimize(e.data.data());
    ++req.frame;
    lit_pixels = 0;
    for (float v : e.data) lit_pixels += v != 0.0f;
  }
  const double pixels = static_cast<double>(sc.rig.sensor.camera.width_px) * sc.rig.sensor.camera.height_px;
  const double iterations = static_cast<double>(state.iterations());
  state.counters["pixel_samples_per_s"] =
      benchmark::Counter(pixels * req.samples_per_pixel * iterations, benchmark::Counter::kIsRate);
  state.counters["traced_rays_per_s"] =
      benchmark::Counter((pixels + lit_pixels * req.samples_per_pixel) * iterations, benchmark::Counter::kIsRate);
  state.counters["lit_fraction"] = lit_pixels / pixels;
}
BENCHMARK(BM_LabRenderFrame)->Args({1, 16})->Args({2, 16})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LabTruth300Points(benchmark::State& state) {
  const auto sc = DefaultLabScenario();
  const starsim::sim::LabRig rig(sc.rig);
  const auto pts = starsim::sim::GridPoints(1024, 768, 20, 15);
  for (auto _ : state) {
    for (const auto& p : pts) benchmark::DoNotOptimize(rig.TraceProjectorPoint(p));
  }
}
BENCHMARK(BM_LabTruth300Points)->Unit(benchmark::kMicrosecond);

void BM_LabRigBuild(benchmark::State& state) {
  auto sc = DefaultLabScenario();
  if (state.range(0) > 0) {
    sc.rig.screen.shape = starsim::sim::ScreenShape::kMesh;
    sc.rig.screen.mesh_cells = static_cast<int>(state.range(0));
  }
  for (auto _ : state) {
    const starsim::sim::LabRig rig(sc.rig);
    benchmark::DoNotOptimize(&rig);
  }
}
BENCHMARK(BM_LabRigBuild)->Arg(0)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

// main(): bench/bench_main.cc
