// The PSF survey (calib/psf_survey.h): the BVN fit of eq. 4.4–4.7 against
// exact pixel integrals of a known BVN (noiseless: exact; noisy: unbiased,
// with the sandwich covariance right), the per-image statuses (clipped,
// saturated, no source, missing angles), the look-up table and the maps.
#include "calib/psf_survey.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/random.h"
#include "optics/psf.h"

namespace starsim::calib {
namespace {

constexpr double kBlack = 100, kGain = 0.618, kRead = 2.0;

// A frame (window at x0, y0 of a 2592 × 1944 GRBG sensor) holding one BVN
// of `flux_e` per channel at (mx, my) over a flat background, with Poisson
// and read noise when `seed` is non-zero.
detector::Frame BvnFrame(const optics::BivariateNormal& s, double mx, double my, double flux_e, uint64_t seed, int x0 = 1000,
                         int y0 = 500, int size = 32, double background_e = 5) {
  detector::Frame f;
  f.dn = Image<uint16_t>(size, size);
  f.meta.gain_dn_per_e = kGain, f.meta.black_level_dn = kBlack, f.meta.adc_bits = 12;
  f.meta.sensor_width_px = 2592, f.meta.sensor_height_px = 1944;
  f.meta.origin_x_px = x0, f.meta.origin_y_px = y0;
  DrawSequence rng = CounterRng(seed, Stream::kScenarioSampling).At(7, 0, 0);
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const double x = x0 + i, y = y0 + j;
      double e = background_e + flux_e * optics::GaussianPsf::PixelIntegral(s, mx, my, x, x + 1, y, y + 1);
      if (seed) e = static_cast<double>(rng.Poisson(e)) + kRead * rng.Normal();
      f.dn.at(i, j) = static_cast<uint16_t>(std::clamp(std::lround(kBlack + kGain * e), 0L, 4095L));
    }
  }
  return f;
}

const optics::BivariateNormal kShape{1.2, 0.9, 0.3};

// Noiseless, unquantised: the fit returns the BVN it was given (Gauss–Legendre
// pixel integral vs the exact one: < 1e-4 px).
TEST(PsfSurvey, NoiselessBvnIsRecovered) {
  WindowPixels px;
  px.window = {1010, 510, 15, 15};
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i < 15; ++i) {
      const double x = 1010 + i, y = 510 + j;
      px.signal_e.push_back(3.0 + 2e4 * optics::GaussianPsf::PixelIntegral(kShape, 1017.3, 517.8, x, x + 1, y, y + 1));
      px.channel.push_back(1);
    }
  }
  BvnFitOptions o;
  o.tight = true;
  const BvnFit f = FitBvn(px, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.x_px, 1017.3, 1e-5);
  EXPECT_NEAR(f.y_px, 517.8, 1e-5);
  EXPECT_NEAR(f.shape.sigma_x_px, kShape.sigma_x_px, 1e-4);
  EXPECT_NEAR(f.shape.sigma_y_px, kShape.sigma_y_px, 1e-4);
  EXPECT_NEAR(f.shape.rho, kShape.rho, 1e-4);
  EXPECT_NEAR(f.flux_e[1], 2e4, 2.0);
  EXPECT_NEAR(f.background_e, 3.0, 1e-3);
}

// 150 noisy frames: each statistic's pulls (estimate − truth) / σ_sandwich
// have mean 0 within 4/√N and rms 1 within 4/√(2N).
TEST(PsfSurvey, NoisyFitsAreUnbiasedWithTheirCovariance) {
  const int n = 150;
  std::array<double, 5> sum{}, sum2{};
  const Eigen::Matrix<double, 5, 1> truth = (Eigen::Matrix<double, 5, 1>() << 1016.4, 516.7, kShape.sigma_x_px, kShape.sigma_y_px, kShape.rho).finished();
  PsfSurveyOptions so;
  for (int k = 0; k < n; ++k) {
    // One flux per channel: the same per pixel here (a white lamp on equal QE).
    const detector::Frame f = BvnFrame(kShape, truth(0), truth(1), 15000, 1 + k);
    const SurveyRecord r = MeasurePsf(f, "img", PlatformAngles{}, so);
    ASSERT_EQ(r.status, SurveyStatus::kOk) << r.reason;
    for (int q = 0; q < 5; ++q) {
      const double pull = (r.fit.Vector()(q) - truth(q)) / std::sqrt(r.fit.cov(q, q));
      sum[q] += pull, sum2[q] += pull * pull;
    }
  }
  for (int q = 0; q < 5; ++q) {
    const double mean = sum[q] / n, rms = std::sqrt(sum2[q] / n);
    std::printf("statistic %d: mean pull %+.3f, rms pull %.3f\n", q, mean, rms);
    EXPECT_LT(std::fabs(mean), 4.0 / std::sqrt(n)) << q;
    EXPECT_NEAR(rms, 1.0, 4.0 / std::sqrt(2.0 * n)) << q;
  }
}

TEST(PsfSurvey, BadImagesAreExcludedWithTheirReason) {
  PsfSurveyOptions so;
  // Clipped: the spot 3 px from the frame's left edge (the 15 × 15 window leaves it).
  SurveyRecord r = MeasurePsf(BvnFrame(kShape, 1003.2, 516.5, 15000, 3), "edge", PlatformAngles{}, so);
  EXPECT_EQ(r.status, SurveyStatus::kClipped);
  EXPECT_NE(r.reason.find("clipped"), std::string::npos);
  // Saturated: 12-bit full scale reached.
  r = MeasurePsf(BvnFrame(kShape, 1016.2, 516.5, 2e5, 4), "bright", PlatformAngles{}, so);
  EXPECT_EQ(r.status, SurveyStatus::kSaturated);
  EXPECT_NE(r.reason.find("saturated"), std::string::npos);
  // No source: background only.
  r = MeasurePsf(BvnFrame(kShape, 1016.2, 516.5, 0, 5), "dark", PlatformAngles{}, so);
  EXPECT_EQ(r.status, SurveyStatus::kNoSource);
  // Missing angle record: fitted, but not usable by the model.
  r = MeasurePsf(BvnFrame(kShape, 1016.2, 516.5, 15000, 6), "noangles", std::nullopt, so);
  EXPECT_EQ(r.status, SurveyStatus::kMissingAngles);
  EXPECT_TRUE(r.fit.ok);
  std::vector<SurveyRecord> all = {r, r};
  all[1].status = SurveyStatus::kOk;
  const auto counts = CountStatus(all);
  EXPECT_EQ(counts[static_cast<int>(SurveyStatus::kMissingAngles)], 1);
  EXPECT_EQ(counts[static_cast<int>(SurveyStatus::kOk)], 1);
}

TEST(PsfSurvey, LookupTableAndMaps) {
  std::vector<SurveyRecord> recs;
  for (int k = 0; k < 4; ++k) {
    SurveyRecord r;
    r.status = SurveyStatus::kOk;
    r.fit.ok = true;
    r.fit.x_px = k % 2 ? 1900 : 600, r.fit.y_px = k / 2 ? 1500 : 400;
    r.fit.shape = {1.0 + 0.1 * k, 1.0, 0.05 * k};
    recs.push_back(r);
  }
  recs.push_back(recs[0]);
  recs.back().status = SurveyStatus::kSaturated;  // excluded
  recs.back().fit.shape.sigma_x_px = 9;
  const PsfLookupTable lut(recs, 2592, 1944, 2, 2);
  EXPECT_NEAR(lut.At(648, 486).sigma_x_px, 1.0, 1e-12);    // a cell centre
  EXPECT_NEAR(lut.At(1944, 1458).rho, 0.15, 1e-12);
  EXPECT_NEAR(lut.At(1296, 486).sigma_x_px, 1.05, 1e-12);  // halfway: bilinear
  const PsfLookupTable sparse(recs, 2592, 1944, 4, 4);     // empty cells from the nearest filled
  EXPECT_EQ(sparse.count()[3], 0);  // top-right cell: its nearest filled cell holds the record at (1900, 400)
  EXPECT_NEAR(sparse.At(2500, 100).sigma_x_px, 1.1, 1e-12);
  const std::string dir = ::testing::TempDir() + "/psf_survey_maps";
  const auto paths = WriteSurveyMaps(recs, 2592, 1944, 8, 6, dir, "t_");
  ASSERT_EQ(paths.size(), 4u);
  for (const auto& p : paths) EXPECT_GT(std::filesystem::file_size(p), 1000u) << p;
}

}  // namespace
}  // namespace starsim::calib
