// The Fourier-optics Seidel PSF (optics/seidel.h) against analytic limits:
// the Airy pattern, Parseval, the Maréchal approximation, geometric optics of
// defocus and of the astigmatic focal lines, and the wavefront-slope (G-tilt)
// centroid theorem for coma and distortion.
#include "optics/seidel.h"

#include <cmath>
#include <complex>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/errors.h"

namespace starsim::optics {
namespace {

constexpr double kLambda = 500e-9;
constexpr double kFNumber = 4.0;
constexpr double kLambdaF = kLambda * kFNumber;

SeidelLens Perfect() { return SeidelLens{}; }

struct Moments {
  double sum = 0, mx = 0, my = 0, vxx = 0, vyy = 0, vxy = 0;
};

// Moments of the grid (positions relative to the chief ray, metres) over the
// samples within `radius_m` of `centre` (all when radius_m <= 0).
Moments GridMoments(const PsfGrid& g, double radius_m = 0.0, double cx = 0.0, double cy = 0.0) {
  Moments m;
  const int c = g.n / 2;
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < g.n; ++j) {
      for (int i = 0; i < g.n; ++i) {
        const double x = (i - c) * g.dx_m, y = (j - c) * g.dx_m;
        if (radius_m > 0 && std::hypot(x - cx, y - cy) > radius_m) continue;
        const double f = g.value[static_cast<size_t>(j) * g.n + i];
        if (pass == 0) {
          m.sum += f, m.mx += f * x, m.my += f * y;
        } else {
          m.vxx += f * (x - m.mx) * (x - m.mx);
          m.vyy += f * (y - m.my) * (y - m.my);
          m.vxy += f * (x - m.mx) * (y - m.my);
        }
      }
    }
    if (pass == 0) m.mx /= m.sum, m.my /= m.sum;
  }
  m.vxx /= m.sum, m.vyy /= m.sum, m.vxy /= m.sum;
  return m;
}

// Centroid of a periodic grid from the phases of its first two Fourier
// coefficients, x̄_k = −(L/2πk) arg Σ I exp(−2πi k x/L). Unlike the moment
// over one period it is not biased by the halo folded in from outside; x̄_k is
// the mean phase slope over the pupil overlapping itself shifted by k
// samples, so it misses an O(k/R) edge strip; Richardson's 2 x̄_1 − x̄_2
// cancels that, leaving O(1/R²) (0.2% at R = 67 pupil samples).
std::pair<double, double> PhaseCentroid(const PsfGrid& g) {
  const int c = g.n / 2;
  const double L = g.n * g.dx_m;
  std::complex<double> sx[2], sy[2];
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const double f = g.value[static_cast<size_t>(j) * g.n + i];
      for (int k = 0; k < 2; ++k) {
        sx[k] += f * std::polar(1.0, -2 * M_PI * (k + 1) * (i - c) * g.dx_m / L);
        sy[k] += f * std::polar(1.0, -2 * M_PI * (k + 1) * (j - c) * g.dx_m / L);
      }
    }
  auto x = [&](const std::complex<double>* s) {
    return 2 * (-L / (2 * M_PI) * std::arg(s[0])) - (-L / (4 * M_PI) * std::arg(s[1]));
  };
  return {x(sx), x(sy)};
}

// Energy within radius r (metres) of the centre: each sample is a dx square
// of constant value, its area inside the circle by 16 × 16 sub-samples.
double EncircledEnergy(const PsfGrid& g, double r) {
  const int c = g.n / 2;
  double sum = 0;
  for (int j = 0; j < g.n; ++j) {
    for (int i = 0; i < g.n; ++i) {
      const double x = (i - c) * g.dx_m, y = (j - c) * g.dx_m;
      const double d = std::hypot(x, y);
      double frac;
      if (d < r - g.dx_m) frac = 1;
      else if (d > r + g.dx_m) frac = 0;
      else {
        int in = 0;
        for (int b = 0; b < 16; ++b)
          for (int a = 0; a < 16; ++a) in += std::hypot(x + g.dx_m * ((a + 0.5) / 16 - 0.5), y + g.dx_m * ((b + 0.5) / 16 - 0.5)) <= r;
        frac = in / 256.0;
      }
      sum += frac * g.value[static_cast<size_t>(j) * g.n + i];
    }
  }
  return sum;
}

// The periodic FFT grid folds the halo beyond half its width L back in
// (≈ 0.2 λF#/(L/2) of the light, mostly onto the core), so grid quantities
// are extrapolated to L → ∞ from two grids: q∞ = (L₂ q₂ − L₁ q₁)/(L₂ − L₁).
double ExtrapolateInGridSize(double q1, double l1, double q2, double l2) { return (l2 * q2 - l1 * q1) / (l2 - l1); }

TEST(SeidelPsf, NoAberrationIsTheAiryPattern) {
  // Q = 8: dx = λF#/8, pupils of 96 and 192 samples.
  const int sizes[2] = {768, 1536};
  const double v1 = 3.831705970207512;  // first zero of J1: r = 1.2197 λF#
  const double r_zero = v1 / M_PI * kLambdaF;
  const double ee_airy = 1.0 - std::pow(std::cyl_bessel_j(0.0, v1), 2) - std::pow(std::cyl_bessel_j(1.0, v1), 2);
  EXPECT_NEAR(ee_airy, 0.838, 5e-4);
  double ee[2], peak[2], zero[2], length[2];
  for (int q = 0; q < 2; ++q) {
    const double dx = kLambdaF / 8 * (sizes[0] / 768.0);
    const PsfGrid g = MonochromaticPsf(Perfect(), kFNumber, 0.0, 0.0, kLambda, sizes[q], dx * 1.0, false);
    const int c = g.n / 2;
    int best = -1;
    for (int i = c + 6; i < c + 14; ++i) {
      if (best < 0 || g.value[c * g.n + i] < g.value[c * g.n + best]) best = i;
    }
    // The amplitude changes sign at the zero and is linear there: interpolate
    // ±√I between the two samples that straddle it (the one next to the
    // minimum for which |A| is consistent with a straight line).
    const double am = std::sqrt(g.value[c * g.n + best - 1]), a0 = std::sqrt(g.value[c * g.n + best]),
                 ap = std::sqrt(g.value[c * g.n + best + 1]);
    const bool left = std::fabs((ap - a0) - (am + a0)) < std::fabs((am - a0) - (a0 + ap));
    zero[q] = left ? (best - 1 - c + am / (am + a0)) * g.dx_m : (best - c + a0 / (a0 + ap)) * g.dx_m;
    ee[q] = EncircledEnergy(g, r_zero);
    // The Airy peak holds π D²/(4 λ² f²) dx² per sample = (π/4)(dx/λF#)².
    peak[q] = g.value[c * g.n + c] / (M_PI / 4 / 64.0);
    length[q] = g.n * g.dx_m;
  }
  const double ee_inf = ExtrapolateInGridSize(ee[0], length[0], ee[1], length[1]);
  const double peak_inf = ExtrapolateInGridSize(peak[0], length[0], peak[1], length[1]);
  EXPECT_NEAR(zero[1] / r_zero, 1.0, 0.01) << "first zero at " << zero[1] / kLambdaF << " λF#";
  EXPECT_NEAR(ee_inf / ee_airy, 1.0, 0.01) << "EE(1.22 λF#) = " << ee_inf;
  EXPECT_NEAR(peak_inf, 1.0, 0.01);
  std::printf("measured: Airy first zero at %.5f λF# (analytic %.5f)\n", zero[1] / kLambdaF, r_zero / kLambdaF);
  std::printf("measured: EE(first zero) = %.5f extrapolated from %.5f (L = 96 λF#), %.5f (192 λF#); analytic %.5f\n",
              ee_inf, ee[0], ee[1], ee_airy);
  std::printf("measured: peak / Airy peak = %.5f (grids %.5f, %.5f)\n", peak_inf, peak[0], peak[1]);
}

// The intensity is normalised to the continuous pupil's area π R² (R the
// radius in samples), so the peak is right; the grid then sums (Parseval) to
// Σ|P|²/πR². The area-weighted rim samples (coverage c) hold c² < c of it:
// for a straight edge at a uniform offset ⟨c − c²⟩ = 1/6 per sample of rim,
// so the grid lacks 2πR/6 / πR² = 1/(3R): the halo that the rim's
// sub-sampling tapers (restored in the table, EdgeTaperCorrection).
TEST(SeidelPsf, SumsToThePupilsSquaredCoverageByParseval) {
  SeidelLens lens = SeidelLens::ThesisPrototype();
  const double radius_samples = 0.5 * 384 * (2.2e-6 / 6) / (550e-9 * 2.0);
  for (double h : {0.0, 0.6, 1.0}) {
    const PsfGrid g = MonochromaticPsf(lens, 2.0, h, 0.7, 550e-9, 384, 2.2e-6 / 6, false);
    EXPECT_NEAR((1.0 - g.Sum()) * 3 * radius_samples, 1.0, 0.1) << "H = " << h;
    std::printf("measured: thesis lens H = %.1f monochromatic PSF sum − 1 = %.2e (rim estimate −1/(3R) = %.2e)\n", h,
                g.Sum() - 1.0, -1 / (3 * radius_samples));
  }
  // An obscuration removes ε² of the light and adds its own rim (ε R samples).
  lens.obscuration = 0.3;
  const PsfGrid g = MonochromaticPsf(lens, 2.0, 0.5, 0.0, 550e-9, 384, 2.2e-6 / 6, false);
  EXPECT_NEAR(g.Sum(), 1.0 - 0.09 - 1.3 / (3 * radius_samples), 0.2 / radius_samples);
}

// Maréchal: S ≈ exp(−(2π σ_W / λ)²) for σ_W ≤ λ/14, within 2% (the acceptance).
TEST(SeidelPsf, StrehlFollowsMarechal) {
  const PsfGrid perfect = MonochromaticPsf(Perfect(), kFNumber, 0.0, 0.0, kLambda, 256, kLambdaF / 4, false);
  const int c = perfect.n / 2;
  const double peak0 = perfect.value[c * perfect.n + c];
  struct Case {
    const char* name;
    double sigma_per_unit;  // RMS of the basis term over the unit disc
    void (*set)(SeidelLens*, double);
  };
  const Case cases[] = {
      {"defocus", 1 / std::sqrt(12.0), [](SeidelLens* l, double w) { l->w.w020_m = w; }},
      {"spherical", std::sqrt(4.0 / 45.0), [](SeidelLens* l, double w) { l->w.w040_m = w; }},
      {"balanced spherical", 1 / std::sqrt(180.0), [](SeidelLens* l, double w) { l->w.w040_m = w, l->w.w020_m = -w; }},
      {"astigmatism", 0.25, [](SeidelLens* l, double w) { l->w.w222_m = w; }},
      {"field curvature", 1 / std::sqrt(12.0), [](SeidelLens* l, double w) { l->w.w220_m = w; }},
  };
  for (const Case& cs : cases) {
    for (double frac : {1.0 / 14, 1.0 / 20, 1.0 / 30}) {
      SeidelLens lens;
      cs.set(&lens, frac * kLambda / cs.sigma_per_unit);
      const PsfGrid g = MonochromaticPsf(lens, kFNumber, 1.0, 0.4, kLambda, 256, kLambdaF / 4, false);
      const double strehl = g.value[c * g.n + c] / peak0;
      const double marechal = std::exp(-std::pow(2 * M_PI * frac, 2));
      EXPECT_NEAR(strehl / marechal, 1.0, 0.02) << cs.name << " σ = λ/" << 1 / frac;
      std::printf("measured: %s σ_W = λ/%.0f: Strehl %.5f, Maréchal %.5f, ratio %.5f\n", cs.name, 1 / frac, strehl, marechal,
                  strehl / marechal);
    }
  }
  // Pure defocus has the closed form S = sinc²(π W020 / λ).
  SeidelLens lens;
  lens.w.w020_m = 0.2474 * kLambda;
  const PsfGrid g = MonochromaticPsf(lens, kFNumber, 0.0, 0.0, kLambda, 256, kLambdaF / 4, false);
  const double x = M_PI * 0.2474;
  std::printf("measured: defocus W020 = 0.2474 λ Strehl %.5f vs sinc² %.5f\n", g.value[c * g.n + c] / peak0, std::pow(std::sin(x) / x, 2));
  EXPECT_NEAR(g.value[c * g.n + c] / peak0, std::pow(std::sin(x) / x, 2), 1e-3);
}

TEST(SeidelPsf, LargeDefocusHasTheGeometricRmsRadius) {
  // W020 = 10 λ: a uniform disc of radius a = 4 F# W020 = 40 λF#, RMS radius a/√2.
  SeidelLens lens;
  lens.w.w020_m = 10 * kLambda;
  const PsfGrid g = MonochromaticPsf(lens, kFNumber, 0.0, 0.0, kLambda, 1024, kLambdaF / 2, false);
  const double a = 4 * kFNumber * lens.w.w020_m;
  const Moments m = GridMoments(g, 1.5 * a);
  const double rms = std::sqrt(m.vxx + m.vyy);
  // Diffraction broadens the edge by ~λF# (2.5% of a): the acceptance is 5%.
  EXPECT_NEAR(rms / (a / std::sqrt(2.0)), 1.0, 0.05);
  std::printf("measured: W020 = 10 λ RMS radius / geometric a/√2 = %.5f\n", rms / (a / std::sqrt(2.0)));
  EXPECT_GT(m.sum, 0.99);
}

// Astigmatism and field curvature: the spot is the ellipse between the
// sagittal and tangential focal lines, σ_s = 2F#|W020 + W220 H²| across and
// σ_t = 2F#|W020 + (W220 + W222) H²| along the radial direction.
TEST(SeidelPsf, AstigmaticSpotFollowsTheFocalLines) {
  SeidelLens lens;
  lens.w.w020_m = 4 * kLambda;
  lens.w.w220_m = 1 * kLambda;
  lens.w.w222_m = 4 * kLambda;
  const double azimuth = 30 * M_PI / 180;
  const double ct = std::cos(azimuth), st = std::sin(azimuth);
  for (double h : {0.5, 0.8, 1.0}) {
    const PsfGrid g = MonochromaticPsf(lens, kFNumber, h, azimuth, kLambda, 1024, kLambdaF / 2, false);
    const double sigma_s = 2 * kFNumber * std::fabs(lens.w.w020_m + lens.w.w220_m * h * h);
    const double sigma_t = 2 * kFNumber * std::fabs(lens.w.w020_m + (lens.w.w220_m + lens.w.w222_m) * h * h);
    const Moments m = GridMoments(g, 1.5 * 2 * sigma_t);
    // Rotate the covariance into (radial, tangential) axes.
    const double v_rr = ct * ct * m.vxx + 2 * ct * st * m.vxy + st * st * m.vyy;
    const double v_tt = st * st * m.vxx - 2 * ct * st * m.vxy + ct * ct * m.vyy;
    const double v_rt = ct * st * (m.vyy - m.vxx) + (ct * ct - st * st) * m.vxy;
    EXPECT_NEAR(std::sqrt(v_rr) / sigma_t, 1.0, 0.05) << "H = " << h;
    std::printf("measured: H = %.1f σ_radial/σ_t = %.4f, σ_tangential/σ_s = %.4f, |ρ_rt| = %.5f, ρ_xy = %.4f (expected %.4f)\n", h,
                std::sqrt(v_rr) / sigma_t, std::sqrt(v_tt) / sigma_s, std::fabs(v_rt) / std::sqrt(v_rr * v_tt),
                m.vxy / std::sqrt(m.vxx * m.vyy),
                (sigma_t * sigma_t - sigma_s * sigma_s) * st * ct /
                    std::sqrt((ct * ct * sigma_t * sigma_t + st * st * sigma_s * sigma_s) *
                              (st * st * sigma_t * sigma_t + ct * ct * sigma_s * sigma_s)));
    EXPECT_NEAR(std::sqrt(v_tt) / sigma_s, 1.0, 0.05) << "H = " << h;
    EXPECT_LT(std::fabs(v_rt) / std::sqrt(v_rr * v_tt), 0.01) << "aligned radially, H = " << h;
    // In detector axes: ρ = (σ_t² − σ_s²) sinθ cosθ / (σx σy).
    const double rho_expected = (sigma_t * sigma_t - sigma_s * sigma_s) * st * ct /
                                std::sqrt((ct * ct * sigma_t * sigma_t + st * st * sigma_s * sigma_s) *
                                          (st * st * sigma_t * sigma_t + ct * ct * sigma_s * sigma_s));
    EXPECT_NEAR(m.vxy / std::sqrt(m.vxx * m.vyy), rho_expected, 0.03) << "H = " << h;
  }
}

// The centroid is the pupil-averaged wavefront slope: ⟨∇(ρ³ cos φ)⟩ = 1, so
// coma moves it by 2 F# W131 H; tilt W311 moves it by 2 F# W311 H³.
TEST(SeidelPsf, ComaAndDistortionMoveTheCentroidByTheMeanSlope) {
  const double azimuth = 2.2;
  for (double h : {0.5, 1.0}) {
    SeidelLens lens;
    lens.w.w131_m = 2 * kLambda;
    const PsfGrid g = MonochromaticPsf(lens, kFNumber, h, azimuth, kLambda, 540, kLambdaF / 4, false);
    const auto [mx, my] = PhaseCentroid(g);
    const double shift = 2 * kFNumber * lens.w.w131_m * h;
    EXPECT_NEAR(std::hypot(mx, my) / shift, 1.0, 0.01) << "coma, H = " << h;
    std::printf("measured: coma H = %.1f centroid shift / 2F#W131H = %.5f\n", h, std::hypot(mx, my) / shift);
    EXPECT_NEAR(std::atan2(my, mx), azimuth, 1e-3) << "coma, H = " << h;
  }
  SeidelLens lens;
  lens.w.w311_m = 3 * kLambda;
  const double h = 0.8;
  const PsfGrid g = MonochromaticPsf(lens, kFNumber, h, azimuth, kLambda, 540, kLambdaF / 4, true);
  const double shift = 2 * kFNumber * lens.w.w311_m * h * h * h;
  const auto [mx, my] = PhaseCentroid(g);
  EXPECT_NEAR(mx, shift * std::cos(azimuth), 0.01 * kLambdaF);
  EXPECT_NEAR(my, shift * std::sin(azimuth), 0.01 * kLambdaF);
  std::printf("measured: W311 centroid shift / 2F#W311H³ = %.6f\n", std::hypot(mx, my) / shift);
}

TEST(SeidelPsf, W311IsTheEquivalentBrownConradyDistortion) {
  CameraParams cp;  // thesis prototype geometry, F/2
  const double w311 = -4.5e-6;
  cp.distortion = DistortionWithSeidelW311(cp, w311, "test");
  const Camera cam(cp);
  const double corner_px = std::hypot(1296.0, 972.0);
  for (double h : {0.3, 0.7, 1.0}) {
    for (double az : {0.3, 2.0, 4.0}) {
      const Eigen::Vector2d ideal(1296.0 + h * corner_px * std::cos(az), 972.0 + h * corner_px * std::sin(az));
      const Eigen::Vector2d moved = cam.distortion().DistortedFromIdeal(ideal);
      const double expected_px = 2 * cam.f_number() * w311 * h * h * h / cp.pitch_m;
      const Eigen::Vector2d radial(std::cos(az), std::sin(az));
      EXPECT_NEAR((moved - ideal).dot(radial), expected_px, 1e-9);
      EXPECT_NEAR((moved - ideal).dot(Eigen::Vector2d(-radial.y(), radial.x())), 0.0, 1e-9);
    }
  }
  CameraParams thesis;
  thesis.distortion.model = DistortionModel::kThesisRadial;
  EXPECT_THROW(DistortionWithSeidelW311(thesis, w311, "test"), InputError);
}

// ---- The table and its stamps (default lens) --------------------------------

class SeidelTableTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    camera_ = new Camera(CameraParams{});
    psf_ = new SeidelPsf(SeidelLens::ThesisPrototype(), *camera_, QuantumEfficiency::Default());
  }
  static void TearDownTestSuite() {
    delete psf_;
    delete camera_;
  }
  static Camera* camera_;
  static SeidelPsf* psf_;
};
Camera* SeidelTableTest::camera_ = nullptr;
SeidelPsf* SeidelTableTest::psf_ = nullptr;

struct StampMoments {
  double sum = 0, mx = 0, my = 0, vxx = 0, vyy = 0, vxy = 0;
};
StampMoments Of(const PsfStamp& st) {
  StampMoments m;
  for (int j = 0; j < st.height; ++j)
    for (int i = 0; i < st.width; ++i) {
      const double f = st.fraction[j * st.width + i];
      m.sum += f, m.mx += f * (st.x0 + i + 0.5), m.my += f * (st.y0 + j + 0.5);
    }
  m.mx /= m.sum, m.my /= m.sum;
  for (int j = 0; j < st.height; ++j)
    for (int i = 0; i < st.width; ++i) {
      const double f = st.fraction[j * st.width + i] / m.sum;
      const double dx = st.x0 + i + 0.5 - m.mx, dy = st.y0 + j + 0.5 - m.my;
      m.vxx += f * dx * dx, m.vyy += f * dy * dy, m.vxy += f * dx * dy;
    }
  return m;
}

TEST_F(SeidelTableTest, SamplingIsNyquistWithFiveWavelengthsPerChannel) {
  const SeidelTableInfo& info = psf_->info();
  EXPECT_GE(info.q_min, 2.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(info.wavelength_nm[c].size(), 5u);
    double sum = 0;
    for (double w : info.weight_solar[c]) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // R, G and B see different PSFs: their mean wavelengths differ.
  EXPECT_GT(info.wavelength_nm[0][2], info.wavelength_nm[1][2]);
  EXPECT_GT(info.wavelength_nm[1][2], info.wavelength_nm[2][2]);
}

// The true (unfolded) halo outside the window, from two large grids
// extrapolated in 1/L (the folded-in halo falls as c/L), at each channel's
// mean wavelength (the halo is linear in λ) in the centre and the corner.
TEST_F(SeidelTableTest, WindowHoldsAtLeast995PerMilleOfTheTrueHalo) {
  const SeidelLens lens = SeidelLens::ThesisPrototype();
  const SeidelTableInfo& info = psf_->info();
  const double dx = 2.2e-6 / 6;
  for (int c = 0; c < 3; ++c) {
    double mean_nm = 0;
    for (size_t k = 0; k < info.wavelength_nm[c].size(); ++k) mean_nm += info.weight_solar[c][k] * info.wavelength_nm[c][k];
    const int w = info.window_half_px[c];
    for (double h : {0.0, 1.0}) {
      double out[2], length[2];
      const int sizes[2] = {1200, 2160};
      for (int q = 0; q < 2; ++q) {
        SeidelLens no_tilt = lens;
        const PsfGrid g = MonochromaticPsf(no_tilt, 2.0, h, 0.0, mean_nm * 1e-9, sizes[q], dx, false);
        // Star on a pixel corner: the window covers [−w, w]² px.
        double in = 0;
        const int cc = g.n / 2;
        for (int j = -w * 6; j < w * 6; ++j)
          for (int i = -w * 6; i < w * 6; ++i) in += g.value[static_cast<size_t>(cc + j) * g.n + cc + i];
        out[q] = 1 - in;
        length[q] = g.n * dx;
      }
      const double out_true = (length[1] * out[1] - length[0] * out[0]) / (length[1] - length[0]);
      EXPECT_LE(out_true, 0.005) << "channel " << c << " H = " << h;
      std::printf("measured: channel %d H = %.0f window ±%d px: true halo outside %.5f (grids %.5f, %.5f)\n", c, h, w,
                  out_true, out[0], out[1]);
      EXPECT_GE(out_true, 0.002) << "channel " << c << " H = " << h << " (the window is not oversized)";
    }
  }
}

TEST_F(SeidelTableTest, WindowHoldsAtLeast995PerMilleEverywhere) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(psf_->info().enclosed_min[c], 0.995);
    std::printf("measured: channel %d window ±%d px holds ≥ %.5f of the table PSF\n", c, psf_->info().window_half_px[c],
                psf_->info().enclosed_min[c]);
    for (double x : {1296.3, 100.7, 2500.2}) {
      for (double y : {972.6, 50.1, 1900.9}) {
        for (double bv : {-0.2, 0.65, 1.8}) {
          EXPECT_GE(psf_->RenderStar(x, y, c, bv).Sum(), 0.995) << x << "," << y << " channel " << c;
          EXPECT_LE(psf_->RenderStar(x, y, c, bv).Sum(), 1.0 + 1e-6);
        }
      }
    }
  }
}

TEST_F(SeidelTableTest, StampsFollowTheSquaresSymmetry) {
  // Mirror images across the axes through the principal point (1296, 972).
  const PsfStamp a = psf_->Render(1296 + 700.25, 972 + 400.25, 1);
  const PsfStamp b = psf_->Render(1296 - 700.25, 972 + 400.25, 1);
  ASSERT_EQ(a.width, b.width);
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i)
      EXPECT_NEAR(a.fraction[j * a.width + i], b.fraction[j * b.width + (b.width - 1 - i)], 1e-7);
}

TEST_F(SeidelTableTest, StampsFollowTheDiagonalSymmetry) {
  // Mirror across the diagonal through the principal point: the stamps are transposes.
  const PsfStamp a = psf_->Render(1296 + 300.25, 972 + 700.25, 0);
  const PsfStamp b = psf_->Render(1296 + 700.25, 972 + 300.25, 0);
  ASSERT_EQ(a.width, b.height);
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i) EXPECT_NEAR(a.fraction[j * a.width + i], b.fraction[i * b.width + j], 1e-7);
}

TEST_F(SeidelTableTest, EllipseIsAlignedRadiallyAndCentroidMovesByComa) {
  const SeidelLens lens = SeidelLens::ThesisPrototype();
  const double corner = std::hypot(1296.0, 972.0);
  for (double az_deg : {10.0, 37.0, 100.0, 215.0, 300.0}) {
    const double az = az_deg * M_PI / 180, h = 0.9;
    const double x = 1296 + h * corner * std::cos(az) + 0.3, y = 972 + h * corner * std::sin(az) - 0.2;
    const PsfStamp st = psf_->Render(x, y, 1);
    const StampMoments m = Of(st);
    // Major axis along the radial direction (W222 > 0 makes the tangential focal line longer).
    const double angle = 0.5 * std::atan2(2 * m.vxy, m.vxx - m.vyy);
    const double diff = std::remainder(angle - az, M_PI);
    EXPECT_LT(std::fabs(diff), 3 * M_PI / 180) << "azimuth " << az_deg;
    std::printf("measured: stamp at azimuth %.0f°: major axis off radial by %.3f°, centroid − chief − coma = (%.4f, %.4f) px\n",
                az_deg, diff * 180 / M_PI, m.mx - x - 2 * 2.0 * lens.w.w131_m * psf_->FieldHeight(x, y) / 2.2e-6 * std::cos(az),
                m.my - y - 2 * 2.0 * lens.w.w131_m * psf_->FieldHeight(x, y) / 2.2e-6 * std::sin(az));
    // Centroid: 2 F# W131 H outward, for every wavelength (W in metres).
    const double hh = psf_->FieldHeight(x, y);
    const double shift_px = 2 * 2.0 * lens.w.w131_m * hh / 2.2e-6;
    // The light outside the window (1 − Σ, at ≳ W px) bounds the windowed centroid's bias.
    const double bound = (1 - m.sum) * psf_->info().window_half_px[1];
    EXPECT_NEAR(m.mx - x, shift_px * std::cos(az), bound) << "azimuth " << az_deg;
    EXPECT_NEAR(m.my - y, shift_px * std::sin(az), bound) << "azimuth " << az_deg;
  }
}

TEST(SeidelPsfInput, AberrationsTooLargeAreRejectedByName) {
  SeidelLens lens;
  lens.w.w222_m = 200e-6;
  try {
    SeidelPsf psf(lens, Camera(CameraParams{}), QuantumEfficiency::Default());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "psf.w222_um");
  }
  lens = SeidelLens{};
  lens.obscuration = 0.95;
  EXPECT_THROW(SeidelPsf(lens, Camera(CameraParams{}), QuantumEfficiency::Default()), InputError);
}

}  // namespace
}  // namespace starsim::optics
