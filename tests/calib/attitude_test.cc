// Wahba solvers, their covariance and the mock-pattern metrics (issue 5,
// acceptance 4): over 200 Monte Carlo frames the attitude errors are
// consistent with the predicted covariance (NEES in its 95 % interval).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/attitude.h"
#include "calib/centroid.h"
#include "calib/mock_pattern.h"
#include "core/errors.h"
#include "core/random.h"
#include "tests/calib/synthetic_frame.h"

namespace starsim::calib {
namespace {

Eigen::Matrix3d RandomRotation(DrawSequence& d) {
  Eigen::Quaterniond q(d.Normal(), d.Normal(), d.Normal(), d.Normal());
  return q.normalized().toRotationMatrix();
}

std::vector<VectorObservation> NoiselessStars(const Eigen::Matrix3d& r_sensor_from_icrs, int n, DrawSequence& d) {
  std::vector<VectorObservation> obs;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d b(0.2 * (d.Uniform() - 0.5), 0.2 * (d.Uniform() - 0.5), 1.0);
    b.normalize();
    VectorObservation o;
    o.b_sensor = b;
    o.r_icrs = r_sensor_from_icrs.transpose() * b;
    const double s = 1e-5;
    o.cov_rad2 = s * s * (Eigen::Matrix3d::Identity() - b * b.transpose());
    obs.push_back(o);
  }
  return obs;
}

TEST(Wahba, SvdAndDavenportAgreeAndRecoverTruth) {
  const CounterRng rng(3, Stream::kScenarioSampling);
  for (uint64_t t = 0; t < 20; ++t) {
    DrawSequence d = rng.At(t, 0, 0);
    const Eigen::Matrix3d truth = RandomRotation(d);
    const auto obs = NoiselessStars(truth, 2 + static_cast<int>(t % 10), d);
    const AttitudeSolution a = SolveWahba(obs, WahbaSolver::kSvd), b = SolveWahba(obs, WahbaSolver::kDavenportQ);
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_LT(AttitudeErrorRad(a.R_sensor_from_icrs, truth).norm(), 1e-12);
    EXPECT_LT(AttitudeErrorRad(b.R_sensor_from_icrs, truth).norm(), 1e-12);
    EXPECT_GE(a.q_sensor_from_icrs.w(), 0.0);
    // The quaternion rotates the same way (docs/conventions.md).
    EXPECT_LT((a.q_sensor_from_icrs * obs[0].r_icrs - obs[0].b_sensor).norm(), 1e-12);
  }
}

TEST(Wahba, CovarianceIsQuestForIsotropicErrors) {
  // Two orthogonal stars of σ: P = [Σ σ⁻² (I − b bᵀ)]⁻¹.
  std::vector<VectorObservation> obs(2);
  obs[0].b_sensor = obs[0].r_icrs = Eigen::Vector3d::UnitX();
  obs[1].b_sensor = obs[1].r_icrs = Eigen::Vector3d::UnitY();
  for (auto& o : obs) o.cov_rad2 = 1e-8 * (Eigen::Matrix3d::Identity() - o.b_sensor * o.b_sensor.transpose());
  const AttitudeSolution s = SolveWahba(obs);
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.cov_rad2(0, 0), 1e-8, 1e-20);
  EXPECT_NEAR(s.cov_rad2(1, 1), 1e-8, 1e-20);
  EXPECT_NEAR(s.cov_rad2(2, 2), 0.5e-8, 1e-20);
}

TEST(Wahba, FailuresSayWhy) {
  std::vector<VectorObservation> obs(1);
  AttitudeSolution s = SolveWahba(obs);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("at least 2"), std::string::npos);
  obs.resize(2);  // both along +z: collinear
  s = SolveWahba(obs);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("collinear"), std::string::npos);
  obs[1].b_sensor = Eigen::Vector3d(0, 2, 0);
  EXPECT_FALSE(SolveWahba(obs).ok);
  obs[1].b_sensor = Eigen::Vector3d(0, std::nan(""), 1);
  EXPECT_NE(SolveWahba(obs).message.find("non-finite"), std::string::npos);
}

TEST(Wahba, NeesOver200FramesIsConsistent) {
  // Each frame: a random attitude, 12 stars at random places on the default
  // camera's detector, each rendered into its own 24×24 window (Poisson +
  // read noise, V = 3 … 6), centroided by the ML fit whose covariance is
  // propagated to a direction covariance; Wahba's covariance then predicts
  // the attitude error.
  const optics::Camera camera{optics::CameraParams{}};
  const optics::GaussianPsf psf(testing::DefaultPsfShape());
  const CounterRng rng(11, Stream::kScenarioSampling);
  const int frames = 200, stars = 12;
  double nees_sum = 0;
  int solved = 0;
  Eigen::Vector3d err2 = Eigen::Vector3d::Zero(), pred = Eigen::Vector3d::Zero();
  for (int f = 0; f < frames; ++f) {
    DrawSequence d = rng.At(0, f, 0);
    const Eigen::Matrix3d truth = RandomRotation(d);
    std::vector<VectorObservation> obs;
    for (int i = 0; i < stars; ++i) {
      const double x = 20 + d.Uniform() * 2552, y = 20 + d.Uniform() * 1904;
      const Eigen::Vector3d u_sensor = camera.SensorDirectionFromPixel({x, y}).normalized();
      testing::SynthCamera cam;
      cam.width_px = cam.height_px = 24;
      cam.origin_x_px = static_cast<int>(x) - 12, cam.origin_y_px = static_cast<int>(y) - 12;
      cam.background_e = testing::DefaultBackgroundElectrons();
      const testing::SynthStar star{x, y, testing::DefaultStarElectrons(3.0 + 3.0 * d.Uniform())};
      const detector::Frame fr = testing::MakeFrame(psf, cam, {star}, 11, static_cast<uint64_t>(f * stars + i));
      const CentroidEstimate c = EstimateCentroid(ExtractStamp(fr, 12, 12, StampOptions{}), CentroidOptions{});
      ASSERT_TRUE(c.ok) << c.message;
      obs.push_back(ObservationFromCentroid(camera, {c.x_px, c.y_px}, c.cov_px2, truth.transpose() * u_sensor));
    }
    const AttitudeSolution s = SolveWahba(obs);
    ASSERT_TRUE(s.ok) << s.message;
    ++solved;
    nees_sum += AttitudeNees(s, truth);
    const Eigen::Vector3d e = AttitudeErrorRad(s.R_sensor_from_icrs, truth);
    err2 += e.cwiseProduct(e);
    pred += s.cov_rad2.diagonal();
  }
  // Σ NEES ~ χ²(3 · frames); its 95 % interval by Wilson–Hilferty.
  const double k = 3.0 * solved;
  auto chi2 = [k](double z) { return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3); };
  const double lo = chi2(-1.959964) / solved, hi = chi2(1.959964) / solved;
  const double mean = nees_sum / solved;
  const double as = 180 / M_PI * 3600;
  std::printf("mean NEES %.3f over %d frames (95%% interval [%.3f, %.3f]); rms error x/y/z %.2f %.2f %.2f arcsec, "
              "predicted %.2f %.2f %.2f arcsec\n", mean, solved, lo, hi, std::sqrt(err2[0] / solved) * as,
              std::sqrt(err2[1] / solved) * as, std::sqrt(err2[2] / solved) * as, std::sqrt(pred[0] / solved) * as,
              std::sqrt(pred[1] / solved) * as, std::sqrt(pred[2] / solved) * as);
  EXPECT_GT(mean, lo);
  EXPECT_LT(mean, hi);
}

TEST(MockPattern, OctantTriangleHasRightAngles) {
  const Triple t{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  const TripleMetrics m = MeasureTriple(t);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.arc_rad[i], M_PI / 2, 1e-15);
    EXPECT_NEAR(m.dihedral_rad[i], M_PI / 2, 1e-15);
  }
}

TEST(MockPattern, RotatingTriangleIsInvariantAndErrorsAreMeasured) {
  const auto pattern = RotatingTrianglePattern(0.15, 100);
  ASSERT_EQ(pattern.size(), 100u);
  const TripleMetrics first = MeasureTriple(pattern[0]);
  // Equilateral spherical triangle: three equal arcs, chord = √3 sin r.
  EXPECT_NEAR(first.arc_rad[0], 2 * std::asin(std::sqrt(3.0) * std::sin(0.15) / 2), 1e-12);
  for (const Triple& t : pattern) {
    const TripleMetrics m = MeasureTriple(t);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(m.arc_rad[i], first.arc_rad[0], 1e-12);
      EXPECT_NEAR(m.dihedral_rad[i], first.dihedral_rad[0], 1e-12);
    }
  }
  EXPECT_GT(3 * first.dihedral_rad[0], M_PI);  // spherical excess
  auto moved = pattern;
  const double tilt = 1e-4;  // a known rotation of one vertex away from the others
  for (Triple& t : moved) t[0] = (t[0] + tilt * t[0].cross(t[1]).cross(t[0]).normalized() * -1.0).normalized();
  const MockPatternStats s = CompareTriples(moved, pattern);
  EXPECT_NEAR(s.arc_max_rad, tilt, 2e-6);  // arc a–b grows by the tilt
  EXPECT_EQ(CompareTriples(pattern, pattern).arc_max_rad, 0.0);
  EXPECT_THROW(CompareTriples({}, {}), InputError);
}

}  // namespace
}  // namespace starsim::calib
