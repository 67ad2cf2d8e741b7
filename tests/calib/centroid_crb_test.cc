// Centroid estimators against truth and the Cramér–Rao bound (issue 5,
// acceptance 1): on the default camera the ML fit's RMS error is within 1.3×
// the bound for SNR >= 20, and its bias is below 0.01 px at every pixel phase.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "calib/centroid.h"
#include "calib/cramer_rao.h"
#include "tests/calib/synthetic_frame.h"

namespace starsim::calib {
namespace {

using testing::SynthCamera;
using testing::SynthStar;

// Scales a solar-colour star so that its matched-filter SNR is `snr`.
std::array<double, 3> StarForSnr(const optics::Psf& psf, const CrbRequest& base, double snr) {
  double lo = 1, hi = 1e7;
  const auto ratio = testing::DefaultStarElectrons(0.0);
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    CrbRequest r = base;
    for (int c = 0; c < 3; ++c) r.star_e[c] = mid * ratio[c] / ratio[1];
    (CentroidCramerRao(psf, r).snr < snr ? lo : hi) = mid;
  }
  std::array<double, 3> e;
  for (int c = 0; c < 3; ++c) e[c] = lo * ratio[c] / ratio[1];
  return e;
}

struct Stats {
  double sum = 0, sum2 = 0;
  int n = 0;
  void Add(double v) { sum += v, sum2 += v * v, ++n; }
  double Mean() const { return sum / n; }
  double Rms() const { return std::sqrt(sum2 / n); }
  double Sd() const { return std::sqrt(std::max(sum2 / n - Mean() * Mean(), 0.0)); }
};

TEST(CramerRao, ShotNoiseLimitIsSigmaOverRootN) {
  // Mono, no background or read noise, well sampled: Var = (σ² + 1/12)/N.
  const optics::GaussianPsf psf({optics::BivariateNormal{2.0, 2.0, 0}, {2.0, 2.0, 0}, {2.0, 2.0, 0}});
  CrbRequest r;
  r.x_px = 100.3, r.y_px = 50.7;
  r.star_e = {0, 1e4, 0};
  r.read_noise_e = 0;
  r.gain_dn_per_e = 0;
  r.bayer = detector::BayerPattern::kMono;
  const CrbResult b = CentroidCramerRao(psf, r);
  const double expect = std::sqrt((4.0 + 1.0 / 12.0) / 1e4);
  EXPECT_NEAR(b.sigma_x_px / expect, 1.0, 0.01);
  EXPECT_NEAR(b.sigma_y_px / expect, 1.0, 0.01);
  EXPECT_NEAR(b.snr, 100.0, 0.5);  // SNR² = N without background
}

TEST(CramerRao, BackgroundLimitFollowsMortensen) {
  // Mortensen 2010 / Rieger–Stallinga: Var ≈ σa²/N (1 + 4τ + √(2τ/(1 + 4τ))),
  // τ = 2π σa² b²/N. An approximation: 10 %.
  const double sigma = 1.5, n = 3000, bvar = 100;
  const optics::GaussianPsf psf({optics::BivariateNormal{sigma, sigma, 0}, {sigma, sigma, 0}, {sigma, sigma, 0}});
  CrbRequest r;
  r.x_px = 20.5, r.y_px = 20.5;
  r.star_e = {0, n, 0};
  r.background_e = {0, bvar, 0};
  r.read_noise_e = 0;
  r.gain_dn_per_e = 0;
  r.bayer = detector::BayerPattern::kMono;
  const double sa2 = sigma * sigma + 1.0 / 12, tau = 2 * M_PI * sa2 * bvar / n;
  const double mortensen = std::sqrt(sa2 / n * (1 + 4 * tau + std::sqrt(2 * tau / (1 + 4 * tau))));
  EXPECT_NEAR(CentroidCramerRao(psf, r).sigma_x_px / mortensen, 1.0, 0.10);
}

// One Monte Carlo run of every estimator on the default camera at one SNR.
struct RunResult {
  std::array<Stats, 5> err_x;      // pooled over phases, per method
  std::array<double, 5> worst_bias{};  // max over phases |mean error|, per method
  std::array<double, 5> worst_bias_z{};  // max over phases |mean| / standard error
  double crb = 0;                  // mean over phases of the x bound
  int failures = 0;
};

RunResult RunDefaultCamera(double snr, int trials_per_phase, uint64_t seed) {
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  SynthCamera cam;
  cam.background_e = testing::DefaultBackgroundElectrons();
  cam.origin_x_px = 1000, cam.origin_y_px = 800;
  CrbRequest base;
  base.background_e = cam.background_e;
  base.x_px = 1016.5, base.y_px = 816.5;
  const auto star_e = StarForSnr(psf, base, snr);
  RunResult out;
  const std::vector<double> phases = {-0.5, -0.25, 0.0, 0.25};
  const std::array<CentroidMethod, 5> methods = {CentroidMethod::kCog, CentroidMethod::kIwcog,
                                                 CentroidMethod::kGaussLsq, CentroidMethod::kGaussMl,
                                                 CentroidMethod::kThesisMoment};
  StampOptions so;
  int crb_n = 0;
  uint64_t trial = 0;
  for (double px : phases) {
    for (double py : phases) {
      const SynthStar star{1016.5 + px, 816.5 + py, star_e};
      CrbRequest r = base;
      r.x_px = star.x_px, r.y_px = star.y_px, r.star_e = star_e;
      out.crb += CentroidCramerRao(psf, r).sigma_x_px, ++crb_n;
      std::array<Stats, 5> phase_err;
      for (int t = 0; t < trials_per_phase; ++t, ++trial) {
        const detector::Frame f = testing::MakeFrame(psf, cam, {star}, seed, trial);
        // The stamp is centred on the pixel containing the truth (detection is tested elsewhere).
        const Stamp st = ExtractStamp(f, static_cast<int>(star.x_px) - cam.origin_x_px,
                                      static_cast<int>(star.y_px) - cam.origin_y_px, so);
        for (size_t m = 0; m < methods.size(); ++m) {
          CentroidOptions co;
          co.method = methods[m];
          const CentroidEstimate e = EstimateCentroid(st, co);
          if (!e.ok) {
            ++out.failures;
            continue;
          }
          out.err_x[m].Add(e.x_px - star.x_px);
          phase_err[m].Add(e.x_px - star.x_px);
        }
      }
      for (size_t m = 0; m < methods.size(); ++m) {
        const double bias = std::fabs(phase_err[m].Mean());
        out.worst_bias[m] = std::max(out.worst_bias[m], bias);
        out.worst_bias_z[m] = std::max(out.worst_bias_z[m], bias / (phase_err[m].Sd() / std::sqrt(phase_err[m].n)));
      }
    }
  }
  out.crb /= crb_n;
  return out;
}

TEST(CentroidAccuracy, MaximumLikelihoodReachesTheBoundOnTheDefaultCamera) {
  const char* names[5] = {"cog", "iwcog", "lsq", "ml", "thesis"};
  for (double snr : {20.0, 50.0, 200.0}) {
    const int trials = 150;  // per phase, 16 phases: 2400 per SNR; RMS known to 1/√(2·2400) = 1.4 %
    const RunResult r = RunDefaultCamera(snr, trials, 77 + static_cast<uint64_t>(snr));
    EXPECT_EQ(r.failures, 0);
    for (int m = 0; m < 5; ++m) {
      std::printf("SNR %5.0f %-6s rms_x %.5f px  crb %.5f px  ratio %.3f  worst |bias| %.5f px (%.1f se)\n", snr,
                  names[m], r.err_x[m].Rms(), r.crb, r.err_x[m].Rms() / r.crb, r.worst_bias[m], r.worst_bias_z[m]);
    }
    const double se = 1.0 / std::sqrt(2.0 * r.err_x[3].n);
    const double ratio = r.err_x[3].Rms() / r.crb;
    EXPECT_LT(ratio, 1.3) << "SNR " << snr;
    EXPECT_GT(ratio, 1.0 - 4 * se) << "SNR " << snr;  // nothing beats the bound
    // Bias: consistent with zero at every phase, and below 0.01 px.
    EXPECT_LT(r.worst_bias[3], 0.01) << "SNR " << snr;
    EXPECT_LT(r.worst_bias_z[3], 4.0) << "SNR " << snr;
    for (int m = 0; m < 3; ++m) EXPECT_GT(r.err_x[m].Rms() / r.crb, 1.0 - 4 * se) << names[m];
  }
}

TEST(CentroidAccuracy, NoiseFreeMlBiasIsNegligibleAtEveryPhase) {
  // The ML fit on the exact expected image: its systematic bias, 11 × 11 phases.
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  SynthCamera cam;
  cam.background_e = testing::DefaultBackgroundElectrons();
  cam.noise = false;
  const auto star_e = testing::DefaultStarElectrons(5.0);
  double worst = 0;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const SynthStar star{16.0 + 0.1 * i, 16.0 + 0.1 * j, star_e};
      std::vector<double> mean;
      const detector::Frame f = testing::MakeFrame(psf, cam, {star}, 1, 0, &mean);
      Stamp st = ExtractStamp(f, static_cast<int>(star.x_px), static_cast<int>(star.y_px), StampOptions{});
      for (StampPixel& p : st.pixels) {
        p.signal_e = mean[p.y0 * cam.width_px + p.x0];
        p.background_e = cam.background_e[static_cast<int>(f.ChannelOf(p.x0, p.y0))];
      }
      const CentroidEstimate e = EstimateCentroid(st, CentroidOptions{});
      ASSERT_TRUE(e.ok) << e.message;
      worst = std::max({worst, std::fabs(e.x_px - star.x_px), std::fabs(e.y_px - star.y_px)});
    }
  }
  std::printf("noise-free ML worst |bias| over 121 phases: %.2e px\n", worst);
  EXPECT_LT(worst, 1e-3);  // well below the 0.01 px acceptance
}

TEST(CentroidAccuracy, FittedCovarianceMatchesTheBound) {
  // The ML fit's own covariance (inverse Fisher at the estimate) ≈ the CRB.
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  SynthCamera cam;
  cam.background_e = testing::DefaultBackgroundElectrons();
  const SynthStar star{16.3, 15.8, testing::DefaultStarElectrons(6.0)};
  CrbRequest r;
  r.x_px = star.x_px, r.y_px = star.y_px, r.star_e = star.star_e, r.background_e = cam.background_e;
  const double crb = CentroidCramerRao(psf, r).sigma_x_px;
  const detector::Frame f = testing::MakeFrame(psf, cam, {star}, 5, 0);
  const CentroidEstimate e = EstimateCentroid(ExtractStamp(f, 16, 15, StampOptions{}), CentroidOptions{});
  ASSERT_TRUE(e.ok);
  // The fit also estimates σ and sees one noisy realisation: 10 %.
  EXPECT_NEAR(std::sqrt(e.cov_px2(0, 0)) / crb, 1.0, 0.10);
}

TEST(CentroidAccuracy, BayerModesAllWork) {
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  SynthCamera cam;
  cam.background_e = testing::DefaultBackgroundElectrons();
  const SynthStar star{16.3, 15.8, testing::DefaultStarElectrons(3.0)};
  const detector::Frame f = testing::MakeFrame(psf, cam, {star}, 9, 0);
  for (BayerMode mode : {BayerMode::kPerChannel, BayerMode::kGreenOnly, BayerMode::kBin2x2}) {
    StampOptions so;
    so.mode = mode;
    const Stamp st = ExtractStamp(f, 16, 15, so);
    for (CentroidMethod m : {CentroidMethod::kCog, CentroidMethod::kIwcog, CentroidMethod::kGaussLsq, CentroidMethod::kGaussMl}) {
      CentroidOptions co;
      co.method = m;
      const CentroidEstimate e = EstimateCentroid(st, co);
      ASSERT_TRUE(e.ok) << BayerModeName(mode) << " " << CentroidMethodName(m) << ": " << e.message;
      // A V = 3 star (6500 e, unsaturated, CRB ~ 0.005 px); every method within 0.1 px.
      EXPECT_NEAR(e.x_px, star.x_px, 0.1) << BayerModeName(mode) << " " << CentroidMethodName(m);
      EXPECT_NEAR(e.y_px, star.y_px, 0.1) << BayerModeName(mode) << " " << CentroidMethodName(m);
    }
  }
}

TEST(CentroidAccuracy, NativeSolverFindsTheCeresOptimum) {
  // The built-in LM and Ceres minimise the same cost: the same estimate, to
  // far below any statistical error, for faint to bright stars, every Bayer
  // mode, both fits.
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  SynthCamera cam;
  cam.background_e = testing::DefaultBackgroundElectrons();
  double worst = 0, worst_cov = 0;
  int stamps = 0;
  for (double v : {3.0, 5.0, 6.0, 6.5}) {
    for (uint64_t t = 0; t < 6; ++t) {
      const SynthStar star{16.0 + 0.17 * t, 15.6 + 0.13 * t, testing::DefaultStarElectrons(v)};
      const detector::Frame f = testing::MakeFrame(psf, cam, {star}, 31, t);
      for (BayerMode mode : {BayerMode::kPerChannel, BayerMode::kGreenOnly, BayerMode::kBin2x2}) {
        StampOptions so;
        so.mode = mode;
        const Stamp st = ExtractStamp(f, static_cast<int>(star.x_px), static_cast<int>(star.y_px), so);
        for (CentroidMethod m : {CentroidMethod::kGaussLsq, CentroidMethod::kGaussMl}) {
          CentroidOptions co;
          co.method = m;
          const CentroidEstimate a = EstimateCentroid(st, co);
          co.solver = FitSolver::kCeres;
          const CentroidEstimate b = EstimateCentroid(st, co);
          ASSERT_TRUE(a.ok && b.ok) << a.message << " / " << b.message;
          worst = std::max({worst, std::fabs(a.x_px - b.x_px), std::fabs(a.y_px - b.y_px)});
          worst_cov = std::max(worst_cov, std::fabs(a.cov_px2(0, 0) / b.cov_px2(0, 0) - 1));
          ++stamps;
        }
      }
    }
  }
  std::printf("native vs Ceres over %d fits: worst |dx| %.2e px, worst covariance ratio - 1 %.2e\n", stamps, worst,
              worst_cov);
  EXPECT_LT(worst, 1e-5);  // ≪ the bound (≥ 0.005 px here)
  EXPECT_LT(worst_cov, 1e-3);
}

TEST(CentroidAccuracy, AnalyticSCurveMatchesFourierSeriesForWideWindows) {
  // A wide window removes truncation: the windowed form tends to the Poisson-summation series.
  for (double sigma : {0.3, 0.4, 0.5}) {
    for (double ph = -0.45; ph < 0.5; ph += 0.1) {
      EXPECT_NEAR(AnalyticMomentBiasPx(ph, sigma, 12), AnalyticMomentBiasInfinitePx(ph, sigma), 1e-6);
    }
  }
  // docs/references.md, the S-curve bias: σ = 1.0, 5×5 window, max |bias| = 0.055 px.
  double worst = 0;
  for (double ph = 0; ph <= 0.5; ph += 0.001) worst = std::max(worst, std::fabs(AnalyticMomentBiasPx(ph, 1.0, 2)));
  EXPECT_NEAR(worst, 0.055, 0.0015);
}

}  // namespace
}  // namespace starsim::calib
