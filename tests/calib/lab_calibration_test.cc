// The lab-parameter fit (calib/lab_calibration.h) against truth: exact
// recovery from noise-free centroids, the three gauge directions, a Monte
// Carlo of perturbed rigs whose identifiable parameters must fall within the
// reported 3σ, the extended model, multi-start agreement and the errors.
#include "calib/lab_calibration.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/errors.h"
#include "core/random.h"
#include "core/units.h"
#include "detector/fits_io.h"
#include "scenarios/lab_calibrate.h"

namespace starsim::calib {
namespace {


LabFitParams DefaultRigTruth() { return CombineLabParams(ExampleLabParams()); }

// Table 2.2 grid (20 x 15 over 80 % of the LCD).
std::vector<Eigen::Vector2d> Grid(const LabModelConstants& c, int cols, int rows) {
  std::vector<Eigen::Vector2d> g;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      g.emplace_back(c.projector_width_px * (0.1 + 0.8 * i / (cols - 1.0)),
                     c.projector_height_px * (0.1 + 0.8 * j / (rows - 1.0)));
    }
  }
  return g;
}

std::vector<LabPoint> Synthesize(LabModelKind kind, const LabFitParams& truth, const LabModelConstants& c,
                                 const std::vector<Eigen::Vector2d>& grid, double sigma_px, const CounterRng* rng,
                                 uint64_t trial) {
  std::vector<LabPoint> pts;
  for (size_t i = 0; i < grid.size(); ++i) {
    LabPoint p;
    p.projector_px = grid[i];
    if (!PredictSensorPx(kind, truth, c, grid[i], &p.sensor_px)) continue;
    if (rng) {
      auto d = rng->At(trial, 0, i);
      p.sensor_px += sigma_px * Eigen::Vector2d(d.Normal(), d.Normal());
    }
    pts.push_back(p);
  }
  return pts;
}

// A coarse guess as a person sets up a rig: tape-measured lengths (to ~1 cm),
// angles by eye (to ~1°), the nominal focal lengths, OA at the detector centre.
LabFitOptions CoarseOptions(LabModelKind kind, const LabFitParams& truth, const LabModelConstants& c) {
  LabFitOptions o;
  o.model = kind;
  o.initial = truth;
  o.initial[kFP] = 1.0;
  o.initial[kFS] = 1.0;
  for (int i : {kSPx, kSPy, kSPz}) o.initial[i] = std::round(truth[i] * 100.0) / 100.0 + 0.007;
  o.initial[kDPl] = std::round(truth[kDPl] * 20.0) / 20.0;
  for (int i : {kPhiS, kThetaS, kPsiS, kPhiPl, kThetaPl}) o.initial[i] = std::round(truth[i] / kRadPerDeg) * kRadPerDeg + 0.6 * kRadPerDeg;
  o.initial[kOAx] = 0.5 * c.sensor_width_px;
  o.initial[kOAy] = 0.5 * c.sensor_height_px;
  o.initial[kK] = 0.0;
  for (int i = kLabParamCount; i < kLabFitParamCount; ++i) o.initial[i] = 0.0;
  SetDefaultLabBounds(c, &o);
  return o;
}

TEST(LabCalibration, NoiseFreeFitPlacesEveryPointExactlyAndFindsThreeNullDirections) {
  const LabModelConstants c;
  // With K != 0, F_S enters the normalisation of K's radius, so it is only
  // nearly unobservable (singular value ~3e-7 of the largest); at K = 0 it
  // is exactly unobservable but then OA is too (its columns scale with K).
  const LabFitParams truth = DefaultRigTruth();
  const auto grid = Grid(c, 20, 15);
  const auto pts = Synthesize(LabModelKind::kThesis, truth, c, grid, 0, nullptr, 0);
  LabFitOptions o = CoarseOptions(LabModelKind::kThesis, truth, c);
  o.centroid_sigma_px = 0.03;
  const LabFitResult fit = FitLabModel(pts, c, o);
  ASSERT_TRUE(fit.converged) << fit.message;
  EXPECT_TRUE(fit.on_bound.empty());
  EXPECT_LT(fit.rms_px, 1e-7);
  // Placement (the gauge-invariant map) is the truth's.
  for (const auto& p : grid) {
    Eigen::Vector2d a, b;
    ASSERT_TRUE(PredictSensorPx(LabModelKind::kThesis, fit.params, c, p, &a));
    ASSERT_TRUE(PredictSensorPx(LabModelKind::kThesis, truth, c, p, &b));
    EXPECT_LT((a - b).norm(), 1e-6);
  }
  // S_P scales with the fixed D_pl exactly.
  const double scale = fit.params[kDPl] / truth[kDPl];
  for (int i : {kSPx, kSPy, kSPz}) EXPECT_NEAR(fit.params[i], scale * truth[i], 1e-8);
  // 14 parameters, 11 identifiable: the scale, F_P and F_S directions are null.
  EXPECT_EQ(fit.identifiability.rank, 11);
  ASSERT_EQ(fit.identifiability.null_space.size(), 3u);
  bool scale_found = false;
  for (const auto& s : fit.identifiability.null_space) scale_found |= s.find("D_pl") != std::string::npos;
  EXPECT_TRUE(scale_found);
  EXPECT_TRUE(fit.covariance_ok);
  EXPECT_EQ(fit.sigma[kDPl], 0.0);  // fixed
  // ceres::Covariance (DENSE_SVD, gauge tangent space) is our SVD's.
  LabFitOptions oc = o;
  oc.ceres_covariance = false;
  const LabFitResult fc = FitLabModel(pts, c, oc);
  ASSERT_TRUE(fc.covariance_ok);
  for (int i = 0; i < kLabFitParamCount; ++i) {
    EXPECT_NEAR(fc.sigma[static_cast<size_t>(i)], fit.sigma[static_cast<size_t>(i)], 1e-6 * fit.sigma[static_cast<size_t>(i)] + 1e-15)
        << LabFitParamName(i);
  }
}

// Acceptance 1 (model level): perturbed rigs, Gaussian centroid noise, the
// free parameters in the gauge (D_pl, F_P, F_S fixed at the coarse guess)
// against the truth projected to that gauge. With Gaussian errors each
// |z| < 3 holds with p = 0.9973; over 60 rigs × 11 parameters (660 cases)
// the count outside is Binomial(660, 0.0027), mean 1.8, P(> 6) < 0.3 %.
TEST(LabCalibration, PerturbedRigsRecoverIdentifiableParametersWithinThreeSigma) {
  const LabModelConstants c;
  const auto grid = Grid(c, 20, 15);
  const CounterRng perturb(7, 101), noise(7, 202);
  const double sigma_px = 0.03;
  int cases = 0, outside = 0;
  double chi2_sum = 0, dof_sum = 0;
  for (int rig = 0; rig < 60; ++rig) {
    LabFitParams truth = DefaultRigTruth();
    auto d = perturb.At(static_cast<uint64_t>(rig), 0, 0);
    auto u = [&](double half) { return half * (2.0 * d.Uniform() - 1.0); };
    truth[kFP] += u(0.02);
    truth[kFS] += u(0.01);
    truth[kSPx] += u(0.03);
    truth[kSPy] += u(0.03);
    truth[kSPz] += u(0.03);
    for (int i : {kPhiS, kThetaS, kPsiS}) truth[i] += u(1.0 * kRadPerDeg);
    for (int i : {kPhiPl, kThetaPl}) truth[i] += u(2.0 * kRadPerDeg);
    truth[kDPl] += u(0.1);
    truth[kOAx] += u(40);
    truth[kOAy] += u(40);
    truth[kK] = 0.04 * d.Uniform();
    const auto pts = Synthesize(LabModelKind::kThesis, truth, c, grid, sigma_px, &noise, static_cast<uint64_t>(rig));
    LabFitOptions o = CoarseOptions(LabModelKind::kThesis, truth, c);
    o.centroid_sigma_px = sigma_px;
    const LabFitResult fit = FitLabModel(pts, c, o);
    ASSERT_TRUE(fit.converged) << fit.message << " rig " << rig << " rms " << fit.rms_px;
    ASSERT_TRUE(fit.covariance_ok);
    const LabFitParams gauge_truth = ProjectToGauge(LabModelKind::kThesis, truth, c, o.fixed, o.initial);
    for (int i = 0; i < kLabParamCount; ++i) {
      if (i == kFP || i == kFS || i == kDPl) continue;
      ++cases;
      const double z = (fit.params[i] - gauge_truth[i]) / fit.sigma[i];
      outside += std::fabs(z) > 3.0;
    }
    chi2_sum += fit.chi2;
    dof_sum += fit.dof;
  }
  std::printf("perturbed rigs: %d of %d (rig, parameter) cases outside 3 sigma; sum chi2 %.1f over %.0f dof\n", outside,
              cases, chi2_sum, dof_sum);
  EXPECT_EQ(cases, 660);
  EXPECT_LE(outside, 6) << outside << " of " << cases << " outside 3 sigma";
  // Σ χ² ~ χ²(Σ dof): mean Σ dof, sd √(2 Σ dof) ≈ 190 for 35 000 dof.
  EXPECT_NEAR(chi2_sum, dof_sum, 4.0 * std::sqrt(2.0 * dof_sum));
}

TEST(LabCalibration, ExtendedModelRemovesProjectorDistortionAndScreenBow) {
  const LabModelConstants c;
  // Projector distortion and a screen bow of R = 8 m, seen from 0.4 m
  // beside the projector (with the sensor close to the projector axis the
  // thesis model's K and OA absorb both almost entirely:
  // docs/lab_calibration.md).
  LabFitParams truth = DefaultRigTruth();
  truth[kSPx] = 0.4;
  truth[kThetaS] = -std::atan(0.4 / 1.5);
  truth[kFitK1P] = 0.25;
  truth[kFitKappaPl] = 1.0 / 8.0;
  const auto grid = Grid(c, 20, 15);
  const CounterRng noise(9, 303);
  const double sigma_px = 0.03;
  const auto pts = Synthesize(LabModelKind::kExtended, truth, c, grid, sigma_px, &noise, 0);
  LabFitOptions thesis = CoarseOptions(LabModelKind::kThesis, truth, c);
  thesis.centroid_sigma_px = sigma_px;
  const LabFitResult f14 = FitLabModel(pts, c, thesis);
  LabFitOptions ext = CoarseOptions(LabModelKind::kExtended, truth, c);
  ext.centroid_sigma_px = sigma_px;
  const LabFitResult f17 = FitLabModel(pts, c, ext);
  ASSERT_TRUE(f17.converged) << f17.message;
  // The 14-parameter model leaves structured residuals far above the noise;
  // the extended one is at the noise: χ²/dof = 1 ± √(2/dof) (dof ≈ 586).
  std::printf("extended rig: 14-parameter rms %.4f px, chi2/dof %.2f; 17-parameter rms %.4f px, chi2/dof %.3f\n",
              f14.rms_px, f14.chi2 / f14.dof, f17.rms_px, f17.chi2 / f17.dof);
  EXPECT_GT(f14.chi2 / f14.dof, 1.4);
  EXPECT_NEAR(f17.chi2 / f17.dof, 1.0, 4.0 * std::sqrt(2.0 / f17.dof));
  const LabFitParams gauge_truth = ProjectToGauge(LabModelKind::kExtended, truth, c, ext.fixed, ext.initial);
  for (int i : {kFitK1P, kFitK2P, kFitKappaPl}) {
    std::printf("%s fit %.5g gauge truth %.5g sigma %.2g\n", LabFitParamName(i), f17.params[i], gauge_truth[i], f17.sigma[i]);
    EXPECT_LT(std::fabs(f17.params[i] - gauge_truth[i]), 4.0 * f17.sigma[i]) << LabFitParamName(i);
  }
}

TEST(LabCalibration, MultistartsAgree) {
  const LabModelConstants c;
  const LabFitParams truth = DefaultRigTruth();
  const CounterRng noise(3, 404);
  const auto pts = Synthesize(LabModelKind::kThesis, truth, c, Grid(c, 8, 6), 0.03, &noise, 0);
  LabFitOptions o = CoarseOptions(LabModelKind::kThesis, truth, c);
  o.centroid_sigma_px = 0.03;
  o.multistarts = 8;
  const LabFitResult fit = FitLabModel(pts, c, o);
  ASSERT_TRUE(fit.converged);
  EXPECT_EQ(fit.starts, 9);
  EXPECT_GE(fit.starts_at_best, 7);
  EXPECT_LT(fit.start_spread_px, 1e-4);
}

TEST(LabCalibration, ReportsBadInputClearly) {
  const LabModelConstants c;
  const LabFitParams truth = DefaultRigTruth();
  auto pts = Synthesize(LabModelKind::kThesis, truth, c, Grid(c, 8, 6), 0, nullptr, 0);
  LabFitOptions o = CoarseOptions(LabModelKind::kThesis, truth, c);
  const std::vector<LabPoint> few(pts.begin(), pts.begin() + 5);
  try {
    FitLabModel(few, c, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few calibration points"), std::string::npos) << e.what();
  }
  auto bad = pts;
  bad[3].sensor_px.x() = std::nan("");
  EXPECT_THROW(FitLabModel(bad, c, o), InputError);
  LabFitOptions out = o;
  out.initial[kK] = 0.9;
  EXPECT_THROW(FitLabModel(pts, c, out), InputError);
  // A bound that excludes the truth: the fit lands on it and says so.
  LabFitOptions tight = o;
  tight.upper[kK] = 0.01;
  const LabFitResult fit = FitLabModel(pts, c, tight);
  ASSERT_EQ(fit.on_bound.size(), 1u);
  EXPECT_EQ(fit.on_bound[0], kK);
  try {
    RequireUsableFit(fit, tight);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("K = "), std::string::npos) << e.what();
  }
  LabFitOptions few_iter = o;
  few_iter.max_iterations = 1;
  const LabFitResult f1 = FitLabModel(pts, c, few_iter);
  EXPECT_FALSE(f1.converged);
  EXPECT_THROW(RequireUsableFit(f1, few_iter), InputError);
}

}  // namespace
}  // namespace starsim::calib

// ---- the pipeline (scenarios/lab_calibrate.h) ---------------------------

namespace starsim::scenarios {
namespace {

TEST(LabCalibrate, BinaryCodesLabelEveryPointInLog2Frames) {
  const auto frames = BinaryCodedFrames(300);
  ASSERT_EQ(frames.size(), 11u);  // ⌈log₂ 301⌉ + 2
  for (int i = 0; i < 300; ++i) {
    std::vector<bool> lit(frames.size());
    for (size_t k = 0; k < frames.size(); ++k) lit[k] = std::find(frames[k].begin(), frames[k].end(), i) != frames[k].end();
    EXPECT_EQ(DecodeBinary(lit, 300), i);
    lit[3] = !lit[3];  // one missed or spurious spot breaks the parity
    EXPECT_EQ(DecodeBinary(lit, 300), -1);
  }
}

// Acceptance 1 end to end: the ray-traced default rig, the 8 x 6 grid in 8
// coded frames, the realistic detector; the identifiable parameters against
// the truth projected to the fit's gauge, within the reported 3σ (the
// covariance scaled by χ²/dof, which carries the renderer's sampling noise).
// Then the same frames read back as captured frames give the same fit, and
// frames of mixed sizes are refused.
TEST(LabCalibrate, RayTracedRigRecoversTruthAndReadsItsFramesBack) {
  const LabScenario sc = DefaultLabScenario();
  const auto dir = std::filesystem::temp_directory_path() / ("starsim_lab_calibrate_" + std::to_string(::getpid()));
  LabCalibrateOptions o;
  o.grids = {{8, 6}};
  o.mock_steps = 0;
  o.extended = false;
  o.multistarts = 0;
  o.write_frames = true;
  const LabCalibrateSummary s = RunLabCalibration(sc, o, dir / "rendered", nullptr);
  ASSERT_EQ(s.thesis.size(), 1u);
  const auto& g = s.thesis[0];
  EXPECT_EQ(g.matched, 48);
  EXPECT_EQ(g.frames, 8);
  EXPECT_LT(g.placement_mean_rad * 180.0 / M_PI, 0.0007);
  const calib::LabModelConstants c = LabConstantsFromRig(sc.rig);
  const calib::LabFitParams truth = calib::CombineLabParams(LabParamsFromRig(sc.rig));
  const calib::LabFitParams gauge = calib::ProjectToGauge(calib::LabModelKind::kThesis, truth, c, {calib::kFP, calib::kFS, calib::kDPl}, g.fit.params);
  int outside = 0;
  for (int i = 0; i < calib::kLabParamCount; ++i) {
    if (i == calib::kFP || i == calib::kFS || i == calib::kDPl) continue;
    const double z = (g.fit.params[i] - gauge[i]) / g.fit.sigma[i];
    std::printf("%-9s fit %.8g gauge truth %.8g sigma %.3g z %.2f\n", calib::LabParamName(i), g.fit.params[i], gauge[i], g.fit.sigma[i], z);
    outside += std::fabs(z) > 3.0;
  }
  EXPECT_EQ(outside, 0);
  // The same frames as captured frames.
  LabCalibrateOptions read = o;
  read.write_frames = false;
  read.frames_dir = (dir / "rendered" / "frames").string();
  const LabCalibrateSummary r = RunLabCalibration(sc, read, dir / "read", nullptr);
  EXPECT_FALSE(r.thesis[0].has_truth);
  for (int i = 0; i < calib::kLabParamCount; ++i) EXPECT_EQ(r.thesis[0].fit.params[i], g.fit.params[i]);
  // A frame of another size in the folder.
  detector::Frame small = detector::ReadFits(dir / "rendered" / "frames" / "grid_8x6_000.fits");
  small.dn = Image<uint16_t>(64, 48, 0);
  detector::WriteFits(dir / "rendered" / "frames" / "grid_8x6_003.fits", small);
  try {
    RunLabCalibration(sc, read, dir / "read2", nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mixed sizes"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace starsim::scenarios
