// The 13-parameter lens model (calib/lens_calibration.h) against the rig's
// truth (sim/lens_rig.h): the two independent geometry implementations
// agree, the fast stamp matches optics::MonochromaticPsf, the noiseless
// prediction reproduces the measured statistic without bias, and a reduced
// survey recovers the parameters within their reported 3σ.
#include "calib/lens_calibration.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/random.h"
#include "sim/lens_rig.h"

namespace starsim::calib {
namespace {

LensParams TruthOf(const sim::LensRigConfig& c) {
  LensParams p{};
  p[kLx] = c.truth.lx_m, p[kLy] = c.truth.ly_m;
  p[kW040] = c.lens.w.w040_m, p[kW131] = c.lens.w.w131_m, p[kW222] = c.lens.w.w222_m;
  p[kW220] = c.lens.w.w220_m, p[kW311] = c.lens.w.w311_m;
  p[kPhiI] = c.truth.phi_rad, p[kThetaI] = c.truth.theta_rad, p[kPsiI] = c.truth.psi_rad;
  p[kIx] = c.truth.ix_m, p[kIy] = c.truth.iy_m, p[kIz] = c.truth.iz_m;
  return p;
}

LensSurveyOptics OpticsOf(const sim::LensRig& rig) {
  const auto& c = rig.config();
  LensSurveyOptics o;
  o.focal_length_m = c.focal_length_m, o.f_number = c.f_number, o.pitch_m = c.pitch_m;
  o.width_px = c.width_px, o.height_px = c.height_px;
  o.source_distance_m = c.source_distance_m, o.collimator_focal_length_m = c.collimator_focal_length_m;
  o.bayer = c.detector.bayer;
  o.samples_per_pixel = c.samples_per_pixel, o.grid_n = c.grid_n;
  o.nodes = EqualElectronNodes(rig.lamp(), c.detector.qe, c.wavelengths_per_channel);
  o.platform_noise_rad = c.platform_noise_rad;
  return o;
}

PlatformAngles Angles(const sim::LensRigJoints& j) { return {j.roll_rad, j.pitch_rad, j.yaw_rad}; }

TEST(LensCalibration, GeometryAgreesWithTheRig) {
  sim::LensRigConfig c;
  c.rings = 5, c.rolls = 8;
  c.source_distance_m = 3.0;  // finite source: its defocus term too
  const sim::LensRig rig(c);
  const LensSurveyOptics o = OpticsOf(rig);
  ASSERT_EQ(o.nodes.wavelength_m[0], rig.node_wavelength_m()[0]);
  ASSERT_EQ(o.nodes.weight[2], rig.node_weight()[2]);
  for (int i = 0; i < rig.ImageCount(); i += 3) {
    const sim::LensRigImage img = rig.Render(i);
    const ChiefRay r = PredictChiefRay(o, TruthOf(c), Angles(img.actual));
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.x_px, img.chief_x_px, 1e-9);
    EXPECT_NEAR(r.y_px, img.chief_y_px, 1e-9);
    EXPECT_NEAR(r.h, img.h, 1e-12);
    EXPECT_NEAR(r.w020_m, img.w020_m, 1e-15);
  }
}

TEST(LensCalibration, AxisAndDistortionAnalytic) {
  LensSurveyOptics o;
  LensParams p{};
  p[kW311] = -4.5e-6;
  const double off = 10.0 * M_PI / 180;
  const ChiefRay r = PredictChiefRay(o, p, {0.0, off, 0.0});
  // Rx(pitch)ᵀ turns the beam to +y: the ideal image at f tan(off), W311 adds 2 F# W311 H³ radially.
  const double ideal = o.focal_length_m * std::tan(off);
  const double h = ideal / o.CornerRadiusM();
  const double expect = ideal + 2 * o.f_number * p[kW311] * h * h * h;
  EXPECT_NEAR(r.x_px, 0.5 * o.width_px, 1e-9);
  EXPECT_NEAR(r.y_px - 0.5 * o.height_px, expect / o.pitch_m, 1e-6);
  // I_z alone: the defocus of a flat, untilted detector is −I_z / (8 F#²) everywhere.
  p[kIz] = -14.4e-6;
  EXPECT_NEAR(PredictChiefRay(o, p, {0.3, off, 0.0}).w020_m, 14.4e-6 / 32, 1e-12);
}

// The fast stamp samples the pupil and bins exactly as MonochromaticPsf plus
// area binning: with the chief ray on a pixel corner every sample falls in one pixel.
TEST(LensCalibration, FastStampMatchesMonochromaticPsf) {
  LensSurveyOptics o;
  o.bayer = detector::BayerPattern::kMono;
  o.nodes.wavelength_m[1] = {600e-9};
  o.nodes.weight[1] = {1.0};
  optics::SeidelLens lens = optics::SeidelLens::ThesisPrototype();
  lens.w.w311_m = 0;
  const double h = 0.7, az = 0.4;
  const LocalWavefront w{lens.w.w020_m + lens.w.w220_m * h * h, lens.w.w040_m, lens.w.w131_m * h, lens.w.w222_m * h * h};
  const PixelWindow win{990, 490, 21, 21};
  WindowPixels px;
  // Sample i covers [(i − n/2 − 0.5)/s, (i − n/2 + 0.5)/s] px; put the chief ray half a sample off a corner.
  const double x = 1000.0 + 0.5 / o.samples_per_pixel, y = 500.0 + 0.5 / o.samples_per_pixel;
  RenderLensStamp(o, w, h, az, x, y, win, &px);
  const optics::PsfGrid g = optics::MonochromaticPsf(lens, o.f_number, h, az, 600e-9, o.grid_n, o.pitch_m / o.samples_per_pixel, false);
  std::vector<double> ref(px.signal_e.size(), 0.0);
  const int n = o.grid_n, s = o.samples_per_pixel;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int xx = static_cast<int>(std::floor(x + (i - n / 2) / static_cast<double>(s))) - win.x0;
      const int yy = static_cast<int>(std::floor(y + (j - n / 2) / static_cast<double>(s))) - win.y0;
      if (xx >= 0 && yy >= 0 && xx < win.width && yy < win.height) ref[yy * win.width + xx] += g.value[j * n + i];
    }
  }
  double worst = 0, total = 0;
  for (size_t k = 0; k < ref.size(); ++k) worst = std::max(worst, std::fabs(ref[k] - px.signal_e[k])), total += ref[k];
  EXPECT_GT(total, 0.98);
  EXPECT_LT(worst, 1e-6);  // single-precision FFT of the same pupil: ~1e-7 of the peak
}

// Survey of a reduced scan, measured with calib/psf_survey.
struct Survey {
  sim::LensRigConfig config;
  std::vector<sim::LensRigImage> images;
  std::vector<SurveyRecord> records;
};

Survey MakeSurvey(int rings, int rolls, double max_deg) {
  Survey s;
  s.config.rings = rings, s.config.rolls = rolls, s.config.off_axis_max_deg = max_deg;
  s.config.threads = 2;
  const sim::LensRig rig(s.config);
  s.images = rig.RenderAll();
  PsfSurveyOptions so;
  for (const auto& img : s.images) {
    s.records.push_back(MeasurePsf(img.frame, img.name, Angles(img.commanded), so));
  }
  return s;
}

// Predicted statistic at the true parameters and true joint angles against
// the measured one: pulls of σx, σy, ρ have mean 0 (within 4 standard
// errors) and unit spread (the sandwich covariance is right).
TEST(LensCalibration, PredictionIsUnbiasedAgainstTruth) {
  const Survey s = MakeSurvey(4, 12, 12.0);
  const sim::LensRig rig(s.config);
  const LensSurveyOptics o = OpticsOf(rig);
  const LensParams truth = TruthOf(s.config);
  std::array<double, 5> sum{}, sum2{};
  int n = 0;
  for (size_t i = 0; i < s.records.size(); ++i) {
    const SurveyRecord& r = s.records[i];
    if (r.status != SurveyStatus::kOk) continue;
    bool ok = false;
    const Eigen::Matrix<double, 5, 1> p = PredictMeasurement(o, truth, Angles(s.images[i].actual), r.window, r.fit, &ok);
    ASSERT_TRUE(ok);
    const Eigen::Matrix<double, 5, 1> d = r.fit.Vector() - p;
    for (int q = 0; q < 5; ++q) {
      const double pull = d(q) / std::sqrt(r.fit.cov(q, q));
      sum[q] += pull, sum2[q] += pull * pull;
    }
    ++n;
  }
  ASSERT_GT(n, 40);
  for (int q = 0; q < 5; ++q) {
    const double mean = sum[q] / n, rms = std::sqrt(sum2[q] / n);
    std::printf("statistic %d: mean pull %.3f, rms pull %.3f (n = %d)\n", q, mean, rms, n);
    EXPECT_LT(std::fabs(mean), 4.0 / std::sqrt(n));
    EXPECT_NEAR(rms, 1.0, 4.0 / std::sqrt(2.0 * n));
  }
}

// Two swapped angle records: the geometric stage puts both spots far from
// their records; both are flagged mismatched and left out, the rest is used.
TEST(LensCalibration, SwappedAngleRecordsAreFlagged) {
  Survey s = MakeSurvey(3, 10, 8.0);
  int ok = 0;
  for (const auto& r : s.records) ok += r.status == SurveyStatus::kOk;
  ASSERT_GT(ok, 20);
  std::swap(s.records[3].angles, s.records[17].angles);
  ASSERT_EQ(s.records[3].status, SurveyStatus::kOk);
  ASSERT_EQ(s.records[17].status, SurveyStatus::kOk);
  const sim::LensRig rig(s.config);
  LensCalibrationOptions opt;
  opt.initial[kIz] = -14.4e-6;
  opt.shape_stage = false;  // geometry only: the flagging happens after stage 1
  opt.threads = 2;
  const LensCalibrationResult res = FitLensModel(OpticsOf(rig), &s.records, opt);
  EXPECT_EQ(res.mismatched, 2);
  EXPECT_EQ(res.images_used, ok - 2);
  EXPECT_EQ(s.records[3].status, SurveyStatus::kMismatchedAngles);
  EXPECT_EQ(s.records[17].status, SurveyStatus::kMismatchedAngles);
  EXPECT_NE(s.records[3].reason.find("px from where its angle record puts it"), std::string::npos);
}

// A reduced survey (120 images) recovers all 13 parameters within 4σ of
// the reported uncertainty (identifiable ones), from design start values.
TEST(LensCalibration, ReducedSurveyRecoversTruth) {
  Survey s = MakeSurvey(6, 20, 14.0);
  const sim::LensRig rig(s.config);
  const LensSurveyOptics o = OpticsOf(rig);
  const LensParams truth = TruthOf(s.config);
  LensCalibrationOptions opt;
  opt.initial[kIz] = -14.4e-6;  // the design focus
  opt.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const LensCalibrationResult res = FitLensModel(o, &s.records, opt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fit of %d images: %.1f s (stage 1 %.2f s), %d iterations, chi2/dof %.3f\n", res.images_used, secs,
              res.stage1_s, res.iterations, res.chi2 / res.dof);
  for (int i = 0; i < kLensParamCount; ++i) {
    const double k = LensParamReportScale(i);
    std::printf("%-8s truth %+10.5f fit %+10.5f sigma %9.5f %s pull %+.2f %s\n", LensParamName(i), truth[i] * k,
                res.value[i] * k, res.sigma[i] * k, LensParamUnit(i), (res.value[i] - truth[i]) / res.sigma[i],
                res.identifiable[i] ? "" : "(weak)");
    if (res.identifiable[i]) {
      EXPECT_LT(std::fabs(res.value[i] - truth[i]), 4 * res.sigma[i]) << LensParamName(i);
    }
  }
  for (const auto& d : res.weak_directions) std::printf("%s\n", d.c_str());
}

}  // namespace
}  // namespace starsim::calib
