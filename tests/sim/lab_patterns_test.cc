// Lab test patterns (sim/lab_patterns.h): BVN spots (eq. 2.30–2.32) keep
// their integral, centre and correlation; Table 2.2 grids; the mock triangle.
#include "sim/lab_patterns.h"

#include <cmath>

#include <gtest/gtest.h>

namespace starsim::sim {
namespace {

struct Moments {
  double sum = 0, mx = 0, my = 0, vxx = 0, vyy = 0, vxy = 0;
};

Moments Measure(const Image<float>& img) {
  Moments m;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const double w = img.at(x, y);
      m.sum += w;
      m.mx += w * (x + 0.5);
      m.my += w * (y + 0.5);
    }
  }
  m.mx /= m.sum;
  m.my /= m.sum;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const double w = img.at(x, y), dx = x + 0.5 - m.mx, dy = y + 0.5 - m.my;
      m.vxx += w * dx * dx;
      m.vyy += w * dy * dy;
      m.vxy += w * dx * dy;
    }
  }
  m.vxx /= m.sum;
  m.vyy /= m.sum;
  m.vxy /= m.sum;
  return m;
}

TEST(LabPatterns, BvnSpotKeepsIntegralCentreAndCorrelation) {
  for (double rho : {0.0, 0.5}) {
    BvnSpot s;
    s.centre_px = Eigen::Vector2d(40.3, 35.77);
    s.sigma_px = 2.0;
    s.rho = rho;
    s.amplitude = 0.4;
    SpotOptions o;
    o.linearize = false;
    const auto img = DrawBvnSpots(80, 70, {s}, o);
    const Moments m = Measure(img);
    const double total = s.amplitude * 2 * M_PI * s.sigma_px * s.sigma_px * std::sqrt(1 - rho * rho);
    EXPECT_NEAR(m.sum, total, 1e-6 * total);  // the pixel integrals add up to the BVN's integral (float storage)
    EXPECT_NEAR(m.mx, s.centre_px.x(), 1e-5);
    EXPECT_NEAR(m.my, s.centre_px.y(), 1e-5);
    // Pixel integration adds the box variance 1/12 to each axis (Sheppard).
    EXPECT_NEAR(m.vxx, s.sigma_px * s.sigma_px + 1.0 / 12, 1e-4);
    EXPECT_NEAR(m.vxy, rho * s.sigma_px * s.sigma_px, 1e-4);  // eq. 2.32: V_yx = ρ σ²
  }
}

TEST(LabPatterns, LinearizedSpotEmitsTheBvnLight) {
  BvnSpot s;
  s.centre_px = Eigen::Vector2d(20, 20);
  SpotOptions o;
  o.gamma = 2.2;
  const auto values = DrawBvnSpots(40, 40, {s}, o);
  const double light = std::pow(values.at(20, 20), 2.2);
  EXPECT_NEAR(light, 2 * M_PI * s.sigma_px * s.sigma_px * BvnPixelIntegral(s, 20, 21, 20, 21), 1e-6);
}

TEST(LabPatterns, Table22Grids) {
  const int sizes[4][2] = {{8, 6}, {12, 9}, {16, 12}, {20, 15}};
  const int totals[4] = {48, 108, 192, 300};
  for (int g = 0; g < 4; ++g) {
    const auto pts = GridPoints(1024, 768, sizes[g][0], sizes[g][1]);
    ASSERT_EQ(static_cast<int>(pts.size()), totals[g]);
    EXPECT_DOUBLE_EQ(pts.front().x(), 0.1 * 1024);
    EXPECT_DOUBLE_EQ(pts.front().y(), 0.1 * 768);
    EXPECT_DOUBLE_EQ(pts.back().x(), 0.9 * 1024);  // outer points span 80 %
    EXPECT_DOUBLE_EQ(pts.back().y(), 0.9 * 768);
  }
}

TEST(LabPatterns, MockTriangleIsEquilateralAndRotates) {
  const Eigen::Vector2d c(1296, 972);
  const auto t0 = MockTriangle(c, 600, 0, 100);
  const auto t25 = MockTriangle(c, 600, 25, 100);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR((t0[j] - t0[(j + 1) % 3]).norm(), 600 * std::sqrt(3.0), 1e-9);
    // 25 of 100 steps is a quarter turn.
    const Eigen::Vector2d r = t0[j] - c;
    EXPECT_NEAR((t25[j] - c - Eigen::Vector2d(-r.y(), r.x())).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace starsim::sim
