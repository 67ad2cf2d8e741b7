// Lost-in-space identification + attitude (calib/star_id.h), issue 20
// acceptance 1-4 and 6, on synthetic centroid lists of the embedded catalog
// through the default camera (tests/calib/star_id_synthetic.h; no rendering,
// no detection). One thread.
//
//   BM_DatabaseLoad          read + check + parse the database file (acceptance 4: <= 50 ms)
//   BM_SolveLostInSpace      identification + attitude per frame, median over 1000 frames (<= 5 ms)
//   BM_SolveTracking         the same frames with a 0.2° prior
//   BM_Acceptance/<config>   1000 uniformly random attitudes per configuration:
//                            0 default (acc. 1), 1 five false stars + 10 % missing (acc. 2),
//                            2 assumed focal length 1 % short of the true one (acc. 3),
//                            3 NEES of the covariance (acc. 6, same frames as 0)
// Results and the machine: docs/star_id.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/units.h"
#include "calib/star_id.h"
#include "core/random.h"
#include "sim/catalog.h"
#include "tests/calib/star_id_synthetic.h"

namespace {

using namespace starsim;
using calib::testing::SynthListOptions;

constexpr int kFrames = 1000;

const std::vector<calib::StarIdCatalogStar>& Catalog() {
  static const auto c = calib::testing::StarIdCatalog(sim::LoadEmbeddedCatalog());
  return c;
}

const calib::StarIdDatabase& Database() {
  static const calib::StarIdDatabase db = calib::StarIdDatabase::Build(Catalog(), optics::CameraParams{}, {}, "Hipparcos V <= 8 (embedded)");
  return db;
}

struct Frame {
  Eigen::Matrix3d truth;
  calib::testing::SynthList list;
};

std::vector<Frame> MakeFrames(uint64_t seed, const SynthListOptions& o, double focal_scale) {
  optics::CameraParams p;
  p.focal_length_m *= focal_scale;
  const optics::Camera truth_camera(p);
  const CounterRng rng(seed, Stream::kScenarioSampling);
  std::vector<Frame> frames;
  for (int f = 0; f < kFrames; ++f) {
    DrawSequence d = rng.At(0, static_cast<uint64_t>(f), 0);
    Frame fr;
    fr.truth = calib::testing::UniformRotation(d);
    fr.list = calib::testing::MakeCentroidList(Catalog(), truth_camera, fr.truth, o, d);
    frames.push_back(std::move(fr));
  }
  return frames;
}

const std::vector<Frame>& DefaultFrames() {
  static const auto f = MakeFrames(20, SynthListOptions{}, 1.0);
  return f;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

void BM_DatabaseLoad(benchmark::State& state) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "starsim_star_id_bench.sid";
  Database().Save(path);
  size_t n = 0;
  for (auto _ : state) {
    const calib::StarIdDatabase db = calib::StarIdDatabase::Load(path);
    n = db.patterns().size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["patterns"] = static_cast<double>(n);
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}
BENCHMARK(BM_DatabaseLoad)->Unit(benchmark::kMillisecond);

void BM_DatabaseBuild(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(calib::StarIdDatabase::Build(Catalog(), optics::CameraParams{}, {}, "bench").patterns().size());
  }
}
BENCHMARK(BM_DatabaseBuild)->Unit(benchmark::kMillisecond)->Iterations(1);

// Per-frame times of one pass over the 1000 frames (the solver's own clock).
void Solve(benchmark::State& state, bool tracking) {
  const optics::Camera camera{optics::CameraParams{}};
  const auto& frames = DefaultFrames();
  std::vector<double> t;
  for (auto _ : state) {
    t.clear();
    for (const Frame& f : frames) {
      const Eigen::Matrix3d prior = Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() * f.truth;
      const calib::StarIdResult r = tracking ? calib::SolveTracking(Database(), camera, f.list.centroids, prior, 0.2 * M_PI / 180)
                                             : calib::SolveLostInSpace(Database(), camera, f.list.centroids);
      t.push_back(r.time_s);
      benchmark::DoNotOptimize(r.solved);
    }
  }
  state.counters["median_ms"] = Percentile(t, 0.5) * 1e3;
  state.counters["p99_ms"] = Percentile(t, 0.99) * 1e3;
  state.counters["max_ms"] = Percentile(t, 1.0) * 1e3;
  state.counters["frames"] = static_cast<double>(frames.size());
}
void BM_SolveLostInSpace(benchmark::State& state) { Solve(state, false); }
void BM_SolveTracking(benchmark::State& state) { Solve(state, true); }
BENCHMARK(BM_SolveLostInSpace)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SolveTracking)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Acceptance(benchmark::State& state) {
  const int config = static_cast<int>(state.range(0));
  SynthListOptions o;
  if (config == 1) o.false_stars = 5, o.missing_fraction = 0.1;
  const double focal_scale = config == 2 ? 1.01 : 1.0;
  const auto frames = config == 0 || config == 3 ? DefaultFrames() : MakeFrames(21 + config, o, focal_scale);
  const optics::Camera camera{optics::CameraParams{}};
  int solved = 0, wrong = 0, n_nees = 0;
  double nees = 0;
  std::vector<double> cross, roll, t, stars;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (auto _ : state) {
    for (const Frame& f : frames) {
      const calib::StarIdResult r = calib::SolveLostInSpace(Database(), camera, f.list.centroids);
      t.push_back(r.time_s);
      if (!r.solved) continue;
      const Eigen::Vector3d e = calib::AttitudeErrorRad(r.attitude.R_sensor_from_icrs, f.truth);
      if (e.norm() > 0.1 * M_PI / 180) {
        ++wrong;
        continue;
      }
      ++solved;
      cross.push_back(e.head<2>().norm() * kArcsecPerRad);
      roll.push_back(std::fabs(e.z()) * kArcsecPerRad);
      stars.push_back(static_cast<double>(r.matches.size()));
      bias += e;
      nees += calib::AttitudeNees(r.attitude, f.truth), ++n_nees;
    }
  }
  const double n = static_cast<double>(frames.size());
  auto rms = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(std::max<size_t>(1, v.size())));
  };
  state.counters["identified_pct"] = 100.0 * solved / n;
  state.counters["wrong_pct"] = 100.0 * wrong / n;
  state.counters["cross_rms_as"] = rms(cross);  // |φ_xy|: both axes together
  state.counters["cross_p99_as"] = Percentile(cross, 0.99);
  state.counters["roll_rms_as"] = rms(roll);
  state.counters["roll_p99_as"] = Percentile(roll, 0.99);
  state.counters["median_ms"] = Percentile(t, 0.5) * 1e3;
  state.counters["stars_median"] = Percentile(stars, 0.5);
  if (config == 2) {  // the mean error vector: the bias the focal error causes
    bias /= std::max(1, solved);
    state.counters["bias_x_as"] = bias.x() * kArcsecPerRad;
    state.counters["bias_y_as"] = bias.y() * kArcsecPerRad;
    state.counters["bias_roll_as"] = bias.z() * kArcsecPerRad;
  }
  if (config == 3) {
    const double k = 3.0 * n_nees;
    auto chi2 = [k](double z) { return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3); };
    state.counters["nees_mean"] = nees / n_nees;
    state.counters["nees_lo95"] = chi2(-1.959964) / n_nees;
    state.counters["nees_hi95"] = chi2(1.959964) / n_nees;
  }
}
BENCHMARK(BM_Acceptance)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
