// The thesis centroid (section 2.3.3, eqs. 2.33–2.35) and its systematic
// bias against pixel phase (issue 5, acceptance 2): the measured S-curve
// matches the analytic first-moment bias of a pixel-integrated Gaussian
// truncated by the (2η+1)² window within 10 %.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "calib/centroid.h"
#include "calib/detection.h"
#include "core/errors.h"
#include "tests/calib/synthetic_frame.h"

namespace starsim::calib {
namespace {

using testing::SynthCamera;
using testing::SynthStar;

constexpr double kSigmaPx = 1.15;  // the default camera's PSF

SynthCamera MonoCamera() {
  SynthCamera cam;
  cam.width_px = cam.height_px = 40;
  cam.bayer = detector::BayerPattern::kMono;
  cam.background_e = {12.2, 12.2, 12.2};
  return cam;
}

TEST(ThesisCentroid, FindsOneStarAndItsWindow) {
  const optics::GaussianPsf psf({optics::BivariateNormal{kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}});
  const SynthCamera cam = MonoCamera();
  const SynthStar star{20.2, 19.7, {4e4, 4e4, 4e4}};
  const auto found = ThesisDetectAndCentroid(testing::MakeFrame(psf, cam, {star}, 3, 0), ThesisOptions{});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].peak_x, 20);
  EXPECT_EQ(found[0].peak_y, 19);
  EXPECT_GE(found[0].eta_px, 1);
  EXPECT_NEAR(found[0].x_px, star.x_px, 0.3);
  EXPECT_NEAR(found[0].y_px, star.y_px, 0.3);
}

TEST(ThesisCentroid, LonePixelIsDismissedAsNoise) {
  SynthCamera cam = MonoCamera();
  const optics::GaussianPsf psf({optics::BivariateNormal{kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}});
  detector::Frame f = testing::MakeFrame(psf, cam, {}, 3, 0);
  f.dn.at(10, 10) = 4000;  // a hot pixel
  EXPECT_TRUE(ThesisDetectAndCentroid(f, ThesisOptions{}).empty());
}

TEST(ThesisCentroid, SCurveMatchesTheAnalyticWindowedMoment) {
  const optics::GaussianPsf psf({optics::BivariateNormal{kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}});
  const SynthCamera cam = MonoCamera();
  const double n_e = 4e4;  // peak ≈ 60 % of full scale: η = 2 at the 20 % threshold
  const int trials = 40;
  double worst_diff = 0, amplitude = 0, worst_se = 0;
  uint64_t trial = 0;
  std::printf("phase  measured   analytic   (px)\n");
  for (int k = 0; k < 20; ++k) {
    const double phase = -0.475 + 0.05 * k;
    double sum_meas = 0, sum_pred = 0, sum2 = 0;
    for (int t = 0; t < trials; ++t, ++trial) {
      const SynthStar star{20.5 + phase, 20.2, {n_e, n_e, n_e}};
      const auto found = ThesisDetectAndCentroid(testing::MakeFrame(psf, cam, {star}, 11, trial), ThesisOptions{});
      ASSERT_EQ(found.size(), 1u);
      const ThesisCentroid& c = found[0];
      const double err = c.x_px - star.x_px;
      // The analytic bias for the window this realisation used (its peak pixel and η).
      const double pred = AnalyticMomentBiasPx(star.x_px - (c.peak_x + 0.5), kSigmaPx, c.eta_px,
                                               star.y_px - (c.peak_y + 0.5), cam.background_e[1] / n_e);
      sum_meas += err, sum_pred += pred, sum2 += (err - pred) * (err - pred);
    }
    const double meas = sum_meas / trials, pred = sum_pred / trials;
    const double se = std::sqrt(std::max(sum2 / trials - (meas - pred) * (meas - pred), 0.0) / trials);
    std::printf("%+.3f  %+.5f  %+.5f\n", phase, meas, pred);
    worst_diff = std::max(worst_diff, std::fabs(meas - pred));
    worst_se = std::max(worst_se, se);
    amplitude = std::max(amplitude, std::fabs(pred));
  }
  std::printf("S-curve amplitude %.4f px, worst |measured - analytic| %.4f px (%.1f %%), MC se %.4f px\n", amplitude,
              worst_diff, 100 * worst_diff / amplitude, worst_se);
  EXPECT_GT(amplitude, 20 * worst_se);       // the S-curve is resolved, not noise
  EXPECT_LT(worst_diff, 0.10 * amplitude);   // acceptance 2: within 10 %
}

TEST(ThesisCentroid, BadOptionsAreRejected) {
  const SynthCamera cam = MonoCamera();
  const optics::GaussianPsf psf({optics::BivariateNormal{kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}, {kSigmaPx, kSigmaPx, 0}});
  const detector::Frame f = testing::MakeFrame(psf, cam, {}, 3, 0);
  ThesisOptions o;
  o.threshold_fraction = 1.5;
  EXPECT_THROW(ThesisDetectAndCentroid(f, o), InputError);
  o = ThesisOptions{};
  o.climb_window_px = 8;
  EXPECT_THROW(ThesisDetectAndCentroid(f, o), InputError);
}

}  // namespace
}  // namespace starsim::calib
