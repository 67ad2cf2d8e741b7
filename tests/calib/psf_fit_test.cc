// PSF-matched centroiding (calib/psf_fit.h) on synthetic Seidel stamps:
// issue 21, acceptance 2 with the true PSF model — RMS/√CRB ≤ 1.1 at SNR
// 20–500, bias ≤ 0.003 px at every phase and field position, mean NEES/2 in
// [0.9, 1.1]. The stamps are the renderer's (SeidelPsf::RenderStar, R, G, B
// on a GRBG mosaic) with Poisson shot noise and Gaussian read noise; the CRB
// is the Fisher bound of the same model (position, 3 fluxes, 3 backgrounds).
// Statistical tolerances: with N trials, RMS/√CRB has a relative standard
// error 1/√(2N) and mean NEES/2 (χ²₂/2 per trial) a standard error 1/√N.
#include "calib/psf_fit.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "core/random.h"
#include "optics/seidel.h"
#include "tests/calib/synthetic_psf_stamp.h"

namespace starsim::calib {
namespace {

class PsfFitTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const optics::SeidelLens lens = optics::SeidelLens::ThesisPrototype();
    optics::CameraParams p;
    p.distortion = optics::DistortionWithSeidelW311(p, lens.w.w311_m, "test");
    camera_ = new optics::Camera(p);
    psf_ = new optics::SeidelPsf(lens, *camera_, starsim::QuantumEfficiency::Default());
  }
  static void TearDownTestSuite() {
    delete psf_;
    delete camera_;
  }
  static optics::Camera* camera_;
  static optics::SeidelPsf* psf_;
};
optics::Camera* PsfFitTest::camera_ = nullptr;
optics::SeidelPsf* PsfFitTest::psf_ = nullptr;

using namespace starsim::calib::testing;

TEST_F(PsfFitTest, LocalEpsfReproducesTheRenderedCore) {
  for (auto [x, y] : {std::pair{1296.3, 972.8}, {2500.61, 1850.27}, {120.9, 1500.05}}) {
    const optics::SampledEpsf e = psf_->LocalEpsf(x, y, kBv, 4.5);
    for (int c = 0; c < 3; ++c) {
      const optics::PsfStamp st = psf_->RenderStar(x, y, c, kBv);
      double peak = 0, worst = 0;
      for (double v : st.fraction) peak = std::max(peak, v);
      for (int j = 0; j < st.height; ++j)
        for (int i = 0; i < st.width; ++i) {
          const double dx = st.x0 + i + 0.5 - x, dy = st.y0 + j + 0.5 - y;
          if (std::fabs(dx) > 4.5 || std::fabs(dy) > 4.5) continue;
          double gx, gy;
          worst = std::max(worst, std::fabs(e.Value(c, dx, dy, &gx, &gy) - st.fraction[static_cast<size_t>(j) * st.width + i]));
        }
      EXPECT_LT(worst / peak, 1e-5) << x << "," << y << " channel " << c;
    }
  }
}

// SampleEpsf (any optics::Psf): the prefiltered spline interpolates the
// rendered samples, so at a sampled phase it returns the stamp's values.
TEST_F(PsfFitTest, SampledEpsfOfAnyPsfInterpolatesItsSamples) {
  const double x = 1700.0 + 0.5 - 2.0 / 6, y = 400.0 + 0.5 - 5.0 / 6;  // phases (2, 5) of s = 6
  const optics::SampledEpsf e = SampleEpsf(*psf_, 1700.2, 400.7, kBv, 6, 4);
  for (int c = 0; c < 3; ++c) {
    const optics::PsfStamp st = psf_->RenderStar(x, y, c, kBv);
    double peak = 0, worst = 0;
    for (double v : st.fraction) peak = std::max(peak, v);
    for (int j = 0; j < st.height; ++j)
      for (int i = 0; i < st.width; ++i) {
        const double dx = st.x0 + i + 0.5 - x, dy = st.y0 + j + 0.5 - y;
        if (std::fabs(dx) > 4 || std::fabs(dy) > 4) continue;
        double gx, gy;
        worst = std::max(worst, std::fabs(e.Value(c, dx, dy, &gx, &gy) - st.fraction[static_cast<size_t>(j) * st.width + i]));
      }
    EXPECT_LT(worst / peak, 1e-5) << "channel " << c;
  }
}

struct Stats {
  double bias_x = 0, bias_y = 0, rms_over_crb = 0, nees_half = 0, rms_px = 0;
  int n = 0, failed = 0;
};

Stats RunTrials(const optics::SeidelPsf& psf, double x, double y, double snr, int trials, uint64_t seed) {
  const double total = TotalForSnr(psf, x, y, snr);
  const Stamp mean = MeanStamp(psf, x, y, total, 4);
  // The fit's model is built where the fit starts (a detector's estimate),
  // the bound's at the truth.
  const double x_start = x + 0.2, y_start = y - 0.15;
  const optics::SampledEpsf model = psf.LocalEpsf(x_start, y_start, kBv, 5.0);
  PsfTruth truth;
  truth.x_px = x, truth.y_px = y;
  for (int g = 0; g < 3; ++g) truth.flux_e[g] = total * kShare[g], truth.background_e[g] = kBackgroundE;
  const Eigen::Matrix2d crb = PsfFitCramerRao(mean, psf.LocalEpsf(x, y, kBv, 5.0), truth);
  Stats st;
  double sx = 0, sy = 0, sxx = 0, syy = 0, nees = 0;
  for (int t = 0; t < trials; ++t) {
    const Stamp s = Noisy(mean, seed * 100000 + t);
    // Start as a detector would: within a few tenths of a pixel.
    const PsfFitResult r = FitPsf(s, model, x_start, y_start);
    if (!r.ok) {
      ++st.failed;
      continue;
    }
    const Eigen::Vector2d e(r.x_px - x, r.y_px - y);
    sx += e.x(), sy += e.y(), sxx += e.x() * e.x(), syy += e.y() * e.y();
    nees += e.dot(r.cov_px2.inverse() * e);
    ++st.n;
  }
  st.bias_x = sx / st.n, st.bias_y = sy / st.n;
  st.rms_over_crb = std::sqrt((sxx + syy) / st.n / crb.trace());
  st.rms_px = std::sqrt((sxx + syy) / st.n / 2);
  st.nees_half = nees / st.n / 2;
  std::printf("measured: star (%.2f, %.2f) SNR %.0f: RMS/√CRB %.4f, bias (%+.5f, %+.5f) px, NEES/2 %.4f, √CRB %.5f px,"
              " %d fits, %d failed\n",
              x, y, snr, st.rms_over_crb, st.bias_x, st.bias_y, st.nees_half, std::sqrt(crb.trace() / 2), st.n, st.failed);
  return st;
}

TEST_F(PsfFitTest, TrueModelFitReachesTheCramerRaoBound) {
  const int trials = 600;
  const double se_rms = 1 / std::sqrt(2.0 * trials), se_nees = 1 / std::sqrt(static_cast<double>(trials));
  int seed = 1;
  // Axis, mid-field and the corner; pixel-centre, mid and edge phases.
  for (auto [x, y] : {std::pair{1296.5, 972.5}, {1900.27, 1300.81}, {2570.05, 1925.63}}) {
    for (double snr : {20.0, 100.0, 500.0}) {
      const Stats st = RunTrials(*psf_, x, y, snr, trials, seed++);
      EXPECT_EQ(st.failed, 0);
      EXPECT_LE(st.rms_over_crb, 1.1 + 2 * se_rms) << x << "," << y << " SNR " << snr;
      EXPECT_GE(st.rms_over_crb, 1.0 - 3 * se_rms) << "below the bound: the CRB is wrong";
      EXPECT_NEAR(st.nees_half, 1.0, 0.1 + 2 * se_nees) << x << "," << y << " SNR " << snr;
      // Bias: 0.003 px, plus the trials' own scatter (3 standard errors).
      const double se_bias = st.rms_px / std::sqrt(static_cast<double>(st.n));
      EXPECT_LE(std::hypot(st.bias_x, st.bias_y), 0.003 + 3 * se_bias) << x << "," << y << " SNR " << snr;
    }
  }
}

// The systematic bias, without noise: the mean stamp fitted at 5 × 5 phases
// in the centre, mid-field and the corner (the ML estimate of noise-free data
// is the model's own position error; the noise-driven bias is O(1/SNR²)).
TEST_F(PsfFitTest, NoiseFreeBiasIsBelowThreeMillipixelsAtEveryPhase) {
  double worst = 0;
  for (auto [x0, y0] : {std::pair{1296.0, 972.0}, {1900.0, 1300.0}, {2570.0, 1925.0}, {40.0, 1500.0}}) {
    for (int b = 0; b < 5; ++b) {
      for (int a = 0; a < 5; ++a) {
        const double x = x0 + a / 5.0 + 0.05, y = y0 + b / 5.0 + 0.07;
        const Stamp mean = MeanStamp(*psf_, x, y, TotalForSnr(*psf_, x, y, 100.0), 4);
        const PsfFitResult r = FitPsf(mean, psf_->LocalEpsf(x, y, kBv, 5.0), x + 0.2, y - 0.15);
        ASSERT_TRUE(r.ok) << r.message;
        worst = std::max(worst, std::hypot(r.x_px - x, r.y_px - y));
      }
    }
  }
  std::printf("measured: noise-free PSF-fit bias ≤ %.2e px (100 stars, 4 field points × 25 phases)\n", worst);
  EXPECT_LE(worst, 0.003);
}

}  // namespace
}  // namespace starsim::calib
