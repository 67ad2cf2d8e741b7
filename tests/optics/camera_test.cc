// Projection round trips and closed-form pinhole geometry.
#include "optics/camera.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace starsim::optics {
namespace {

CameraParams WithDistortion(DistortionModel model) {
  CameraParams p;
  p.distortion.model = model;
  p.distortion.k = -0.08;
  p.distortion.k1 = -0.12;
  p.distortion.k2 = 0.05;
  p.distortion.k3 = -0.01;
  p.distortion.p1 = 3e-4;
  p.distortion.p2 = -2e-4;
  p.distortion.center_x_px = 1310.0;  // OA off the principal point
  p.distortion.center_y_px = 960.0;
  p.principal_x_px = 1290.3;
  p.principal_y_px = 975.8;
  return p;
}

TEST(Camera, DefaultsAreTheThesisPrototype) {
  const Camera cam{CameraParams{}};
  EXPECT_DOUBLE_EQ(cam.focal_length_px(), 12e-3 / 2.2e-6);
  EXPECT_DOUBLE_EQ(cam.f_number(), 2.0);
  const Eigen::Vector2d fov_deg = cam.FieldOfViewRad() * 180.0 / M_PI;
  // 2 atan(w p / 2 f): 26.73° x 20.21° (section 1.2: "approximately 26° x 20°").
  EXPECT_NEAR(fov_deg.x(), 2.0 * std::atan(2592 * 2.2e-6 / 2 / 12e-3) * 180 / M_PI, 1e-12);
  EXPECT_NEAR(fov_deg.x(), 26.73, 0.01);
  EXPECT_NEAR(fov_deg.y(), 20.21, 0.01);
}

TEST(Camera, PinholeClosedForm) {
  const Camera cam{CameraParams{}};
  const double f_px = cam.focal_length_px();
  // A ray 5° off axis in +x lands at c_x + f tan 5°.
  const auto p = cam.PixelFromSensorDirection({std::sin(5 * M_PI / 180), 0, std::cos(5 * M_PI / 180)});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 1296.0 + f_px * std::tan(5 * M_PI / 180), 1e-9);
  EXPECT_NEAR(p->y(), 972.0, 1e-9);
  EXPECT_FALSE(cam.PixelFromSensorDirection({0, 0, -1}));
  EXPECT_FALSE(cam.PixelFromSensorDirection({1, 0, 0}));
}

TEST(Camera, ThesisRadialMatchesEquations221To225) {
  const Camera cam{WithDistortion(DistortionModel::kThesisRadial)};
  // Forward model from the thesis: an imaged point s* is corrected to s.
  const Eigen::Vector2d s_star(2400.0, 150.0), oa(1310.0, 960.0);
  const Eigen::Vector2d rel = s_star - oa;
  const double r = rel.norm() / cam.focal_length_px();
  const Eigen::Vector2d expected = oa + rel + rel * (-0.08) * (r * r + r * r * r * r);
  EXPECT_NEAR((cam.distortion().IdealFromDistorted(s_star) - expected).norm(), 0.0, 1e-9);
}

class RoundTrip : public ::testing::TestWithParam<DistortionModel> {};

TEST_P(RoundTrip, PixelDirectionPixelBelow1e9Px) {
  const Camera cam{WithDistortion(GetParam())};
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> ux(-20.0, 2612.0), uy(-20.0, 1964.0);
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p(ux(gen), uy(gen));
    const auto back = cam.PixelFromSensorDirection(cam.SensorDirectionFromPixel(p));
    ASSERT_TRUE(back);
    worst = std::max(worst, (*back - p).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST_P(RoundTrip, DirectionPixelDirection) {
  const Camera cam{WithDistortion(GetParam())};
  std::mt19937_64 gen(6);
  std::uniform_real_distribution<double> angle(-0.2, 0.2);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(angle(gen), angle(gen), 1.0).normalized();
    const auto p = cam.PixelFromSensorDirection(d);
    ASSERT_TRUE(p);
    EXPECT_LT((cam.SensorDirectionFromPixel(*p) - d).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, RoundTrip,
                         ::testing::Values(DistortionModel::kNone, DistortionModel::kThesisRadial,
                                           DistortionModel::kBrownConrady));

}  // namespace
}  // namespace starsim::optics
