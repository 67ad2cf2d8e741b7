// Attitude conventions and round trips.
#include "core/units.h"
#include "sim/attitude.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace starsim::sim {
namespace {


TEST(Attitude, BoresightIsRaDec) {
  const Attitude a = Attitude::FromRaDecRoll(83.8 * kRadPerDeg, -1.0 * kRadPerDeg, 30 * kRadPerDeg);
  EXPECT_LT((a.boresight_icrs() - UnitVectorFromRaDec(83.8 * kRadPerDeg, -1.0 * kRadPerDeg)).norm(), 1e-15);
  // The boresight maps to +z in the sensor frame.
  EXPECT_LT((a.R_sensor_from_icrs() * a.boresight_icrs() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(Attitude, RollZeroPutsNorthDownTheRowsAndEastAlongX) {
  const Attitude a = Attitude::FromRaDecRoll(0.0, 0.0, 0.0);
  // At (0, 0): north is +Z_icrs, east is +Y_icrs.
  EXPECT_LT((a.R_sensor_from_icrs() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((a.R_sensor_from_icrs() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  // Roll 90°: +y points east.
  const Attitude b = Attitude::FromRaDecRoll(0.0, 0.0, 90 * kRadPerDeg);
  EXPECT_LT((b.R_sensor_from_icrs() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(Attitude, IsAProperRotation) {
  const Attitude a = Attitude::FromRaDecRoll(1.0, 0.3, 2.0);
  const Eigen::Matrix3d& R = a.R_sensor_from_icrs();
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(Attitude, RaDecRollRoundTrip) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> ra(0, 2 * M_PI), z(-0.999, 0.999), roll(0, 2 * M_PI);
  for (int i = 0; i < 1000; ++i) {
    const double r = ra(gen), d = std::asin(z(gen)), o = roll(gen);
    double r2, d2, o2;
    Attitude::FromRaDecRoll(r, d, o).ToRaDecRoll(&r2, &d2, &o2);
    EXPECT_NEAR(std::remainder(r2 - r, 2 * M_PI), 0, 1e-12);
    EXPECT_NEAR(d2, d, 1e-12);
    EXPECT_NEAR(std::remainder(o2 - o, 2 * M_PI), 0, 1e-12);
  }
}

TEST(Attitude, QuaternionRoundTripAndConvention) {
  std::mt19937_64 gen(4);
  std::normal_distribution<double> n;
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector4d q(n(gen), n(gen), n(gen), n(gen));
    q.normalize();
    if (q[0] < 0) q = -q;
    const Attitude a = Attitude::FromQuaternionWxyz(q[0], q[1], q[2], q[3]);
    const Eigen::Quaterniond back = a.q_sensor_from_icrs();
    EXPECT_LT((Eigen::Vector4d(back.w(), back.x(), back.y(), back.z()) - q).norm(), 1e-12);
    // u_sensor = q u_icrs q*.
    const Eigen::Vector3d u = Eigen::Vector3d(n(gen), n(gen), n(gen)).normalized();
    const Eigen::Quaterniond qu(0, u.x(), u.y(), u.z());
    const Eigen::Quaterniond rotated = back * qu * back.conjugate();
    EXPECT_LT((rotated.vec() - a.R_sensor_from_icrs() * u).norm(), 1e-12);
  }
  // A 90° rotation about +z (w = x = cos 45°... ) maps +X_icrs to +Y_sensor.
  const Attitude z90 = Attitude::FromQuaternionWxyz(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  EXPECT_LT((z90.R_sensor_from_icrs() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(Attitude, PolesAreWellDefined) {
  const Attitude a = Attitude::FromRaDecRoll(1.0, M_PI / 2, 0.5);
  const Eigen::Matrix3d& R = a.R_sensor_from_icrs();
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT((a.boresight_icrs() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(RaDec, UnitVectorRoundTrip) {
  for (double ra : {0.0, 1.0, 3.0, 6.2}) {
    for (double dec : {-1.5, -0.2, 0.0, 0.9, 1.5}) {
      double r, d;
      RaDecFromUnitVector(UnitVectorFromRaDec(ra, dec), &r, &d);
      EXPECT_NEAR(r, ra, 1e-14);
      EXPECT_NEAR(d, dec, 1e-14);
    }
  }
}

}  // namespace
}  // namespace starsim::sim
