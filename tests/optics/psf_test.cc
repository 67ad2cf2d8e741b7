// The pixel-integrated bivariate normal (eq. 4.4–4.6) against closed forms.
#include "optics/psf.h"

#include <cmath>

#include <gtest/gtest.h>

namespace starsim::optics {
namespace {

// Brute-force midpoint integration of eq. 4.4 over one pixel.
double BruteForcePixel(const BivariateNormal& s, double mx, double my, double x0, double y0) {
  const int n = 400;
  const double h = 1.0 / n;
  const double a = 1.0 / (2 * M_PI * s.sigma_x_px * s.sigma_y_px * std::sqrt(1 - s.rho * s.rho));  // eq. 4.6
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double dx = (x0 + (i + 0.5) * h - mx) / s.sigma_x_px;
      const double dy = (y0 + (j + 0.5) * h - my) / s.sigma_y_px;
      const double z = dx * dx + dy * dy - 2 * s.rho * dx * dy;  // eq. 4.5
      sum += a * std::exp(-z / (2 * (1 - s.rho * s.rho)));       // eq. 4.4
    }
  }
  return sum * h * h;
}

struct StampMoments {
  double sum, mx, my, vxx, vyy, vxy;
};

StampMoments Moments(const PsfStamp& st) {
  StampMoments m{};
  for (int j = 0; j < st.height; ++j) {
    for (int i = 0; i < st.width; ++i) {
      const double f = st.fraction[j * st.width + i];
      const double x = st.x0 + i + 0.5, y = st.y0 + j + 0.5;
      m.sum += f;
      m.mx += f * x;
      m.my += f * y;
    }
  }
  m.mx /= m.sum;
  m.my /= m.sum;
  for (int j = 0; j < st.height; ++j) {
    for (int i = 0; i < st.width; ++i) {
      const double f = st.fraction[j * st.width + i] / m.sum;
      const double dx = st.x0 + i + 0.5 - m.mx, dy = st.y0 + j + 0.5 - m.my;
      m.vxx += f * dx * dx;
      m.vyy += f * dy * dy;
      m.vxy += f * dx * dy;
    }
  }
  return m;
}

class GaussianPsfTest : public ::testing::TestWithParam<BivariateNormal> {};

TEST_P(GaussianPsfTest, PixelIntegralMatchesBruteForce) {
  const BivariateNormal s = GetParam();
  for (double x0 : {-2.0, -1.0, 0.0, 1.0}) {
    for (double y0 : {-2.0, 0.0, 1.0}) {
      EXPECT_NEAR(GaussianPsf::PixelIntegral(s, 0.27, -0.41, x0, x0 + 1, y0, y0 + 1),
                  BruteForcePixel(s, 0.27, -0.41, x0, y0), 2e-6);
    }
  }
}

TEST_P(GaussianPsfTest, StampConservesFluxAndMoments) {
  const BivariateNormal s = GetParam();
  const GaussianPsf psf({s, s, s});
  const PsfStamp st = psf.Render(100.37, 52.81, 1);
  const StampMoments m = Moments(st);
  // Flux: the stamp holds all but < 1e-8 (the acceptance is 1e-4 of the flux).
  EXPECT_NEAR(m.sum, 1.0, 1e-8);
  // Centroid: unbiased up to aliasing ~exp(−2π²σ²) (< 1e-6 for σ ≥ 0.9).
  EXPECT_NEAR(m.mx, 100.37, 1e-6);
  EXPECT_NEAR(m.my, 52.81, 1e-6);
  // Second moments: Sheppard's correction adds 1/12 px² of the pixel box.
  EXPECT_NEAR(m.vxx, s.sigma_x_px * s.sigma_x_px + 1.0 / 12.0, 1e-6);
  EXPECT_NEAR(m.vyy, s.sigma_y_px * s.sigma_y_px + 1.0 / 12.0, 1e-6);
  EXPECT_NEAR(m.vxy, s.rho * s.sigma_x_px * s.sigma_y_px, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shapes, GaussianPsfTest,
                         ::testing::Values(BivariateNormal{1.2, 1.2, 0.0}, BivariateNormal{0.9, 1.6, 0.0},
                                           BivariateNormal{1.5, 1.0, 0.45}, BivariateNormal{1.1, 2.0, -0.7}));

TEST(GaussianPsfFromDefocus, GeometricBlurPlusDiffraction) {
  // 20 µm defocus at F/2: blur disc 10 µm across, σ = 2.5 µm; diffraction
  // 0.42 λ N = 0.462 µm at 550 nm; pitch 2.2 µm.
  const auto shape = GaussianPsfFromDefocus(20e-6, 2.0, 2.2e-6, {600, 550, 470}, 0.0);
  EXPECT_NEAR(shape[1].sigma_x_px, std::hypot(2.5, 0.42 * 0.55 * 2.0) / 2.2, 1e-12);
  EXPECT_GT(shape[0].sigma_x_px, shape[2].sigma_x_px);  // red diffracts more
  // In focus: the Airy core only.
  EXPECT_NEAR(GaussianPsfFromDefocus(0.0, 2.0, 2.2e-6, {550, 550, 550}, 0.0)[1].sigma_x_px, 0.42 * 0.55 * 2 / 2.2, 1e-12);
}

}  // namespace
}  // namespace starsim::optics
