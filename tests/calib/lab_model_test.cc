// The thesis lab model (calib/lab_model.h) against a literal (ρ, θ)
// implementation of eq. 2.1–2.20, closed-form limits, its own inverse, the
// optics/ distortion and the scale gauge S_P, D_pl.
#include "core/units.h"
#include "calib/lab_model.h"

#include <cmath>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "optics/distortion.h"

namespace starsim::calib {
namespace {


LabParams ThesisLikeRig() {
  LabParams lp = ExampleLabParams();
  lp[kFP] = 1.013;  // off nominal, so the focal-length terms are exercised
  lp[kFS] = 0.994;
  lp[kK] = 0.03;
  return lp;
}

// Eq. 2.1–2.20 exactly as printed (with the eq. 2.10 sign of the errata),
// through the angles (ρ, θ), in double.
bool LiteralForward(const LabParams& lp, const LabModelConstants& c, double u, double v, double* out) {
  const double x = (u - c.projector_width_px / 2.0) * c.projector_pitch_m;
  const double y = (v - c.projector_height_px / 2.0) * c.projector_pitch_m;
  const double fp = c.projector_focal_nominal_m;
  const double rho_p = std::atan(std::hypot(x, y) / fp);
  const double theta_p = std::atan2(x, y);
  const double rho_pp = std::atan(std::tan(rho_p) / lp[kFP]);  // eq. 2.1
  const double r = fp * std::tan(rho_pp);                       // eq. 2.4
  const Eigen::Vector3d s(r * std::sin(theta_p), r * std::cos(theta_p), fp);  // eq. 2.3
  const double a = std::sin(lp[kThetaPl]), b = -std::sin(lp[kPhiPl]) * std::cos(lp[kThetaPl]),
               cc = std::cos(lp[kPhiPl]) * std::cos(lp[kThetaPl]);  // eq. 2.6
  const double d = -lp[kDPl] * std::cos(lp[kPhiPl]) * std::cos(lp[kThetaPl]);  // eq. 2.8
  const double t = -d / s.dot(Eigen::Vector3d(a, b, cc));  // eq. 2.10 (errata)
  if (t <= 0) return false;
  const Eigen::Vector3d ip = t * s;  // eq. 2.9
  auto R1 = [](double q) { Eigen::Matrix3d m; m << 1, 0, 0, 0, std::cos(q), -std::sin(q), 0, std::sin(q), std::cos(q); return m; };
  auto R2 = [](double q) { Eigen::Matrix3d m; m << std::cos(q), 0, std::sin(q), 0, 1, 0, -std::sin(q), 0, std::cos(q); return m; };
  auto R3 = [](double q) { Eigen::Matrix3d m; m << std::cos(q), -std::sin(q), 0, std::sin(q), std::cos(q), 0, 0, 0, 1; return m; };
  const Eigen::Matrix3d r_ps = R1(lp[kPhiS]) * R2(lp[kThetaS]) * R3(lp[kPsiS]);  // eq. 2.12
  const Eigen::Vector3d is = r_ps.transpose() * (ip - Eigen::Vector3d(lp[kSPx], lp[kSPy], lp[kSPz]));  // eq. 2.11
  const double rr = std::hypot(is.x(), is.y());                  // eq. 2.14
  const double theta_s = std::atan2(is.x() / rr, is.y() / rr);   // eq. 2.15
  const double rho_sp = std::atan(rr / is.z());                  // eq. 2.16
  const double rho_s = std::atan(lp[kFS] * std::tan(rho_sp));    // eq. 2.17
  const double r_mm = c.sensor_focal_nominal_m * std::tan(rho_s);  // eq. 2.19
  out[0] = c.sensor_width_px / 2.0 + r_mm * std::sin(theta_s) / c.sensor_pitch_m;  // eq. 2.20
  out[1] = c.sensor_height_px / 2.0 + r_mm * std::cos(theta_s) / c.sensor_pitch_m;
  return true;
}

TEST(LabModel, CartesianFormEqualsTheLiteralEquations) {
  const LabModelConstants c;
  const LabParams lp = ThesisLikeRig();
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1024.0), v(0.0, 768.0);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double pu = u(gen), pv = v(gen);
    double a[2], b[2];
    ASSERT_TRUE(LiteralForward(lp, c, pu, pv, a));
    ASSERT_TRUE(ForwardIdealSensorPx<double>(lp.data(), c, pu, pv, b));
    worst = std::max({worst, std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1])});
  }
  // Both are double evaluations of the same geometry: agreement to rounding
  // (≈ 1e-16 relative of ≈ 1e4 px coordinates, times the conditioning of atan/tan).
  EXPECT_LT(worst, 1e-8);
}

TEST(LabModel, AlignedRigIsAMagnification) {
  // Screen perpendicular, sensor at the projector's pinhole looking the same
  // way: the sensor image is the LCD scaled by (F_S f_S / pitch_S) / (F_P f_P / pitch_P).
  const LabModelConstants c;
  LabParams lp{};
  lp[kFP] = 1.1;
  lp[kFS] = 0.9;
  lp[kDPl] = 2.0;
  lp[kOAx] = 1296;
  lp[kOAy] = 972;
  const double m = (0.9 * 12e-3 / 2.2e-6) / (1.1 * 22.1e-3 / 6.45e-6);
  for (double u : {0.0, 100.5, 512.0, 1023.0}) {
    for (double v : {0.0, 384.0, 767.5}) {
      Eigen::Vector2d s;
      ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {u, v}, &s));
      EXPECT_NEAR(s.x(), 1296 + m * (u - 512), 1e-9);
      EXPECT_NEAR(s.y(), 972 + m * (v - 384), 1e-9);
    }
  }
}

TEST(LabModel, KeystoneFromAScreenTilt) {
  // Θ_pl tilts the screen about y (horizontal keystone on the screen, Fig. 2.1).
  const LabModelConstants c;
  LabParams lp{};
  lp[kFP] = lp[kFS] = 1.0;
  lp[kDPl] = 1.5;
  lp[kThetaPl] = 10 * kRadPerDeg;
  Eigen::Vector2d lt, lb, rt, rb;
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {0, 0}, &lt));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {0, 768}, &lb));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {1024, 0}, &rt));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {1024, 768}, &rb));
  // Sensor at the projector pinhole: it sees the LCD undistorted (a central
  // projection of a central projection from the same point).
  EXPECT_NEAR(lb.y() - lt.y(), rb.y() - rt.y(), 1e-9);
  // From a sensor displaced sideways the keystone shows.
  lp[kSPx] = 0.3;
  lp[kSPz] = -0.5;  // behind the projector: depths differ, so heights differ
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {0, 0}, &lt));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {0, 768}, &lb));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {1024, 0}, &rt));
  ASSERT_TRUE(ForwardIdealSensorPx(lp, c, {1024, 768}, &rb));
  EXPECT_GT(std::fabs((lb.y() - lt.y()) - (rb.y() - rt.y())), 1.0);
}

TEST(LabModel, DistortionCorrectionMatchesOpticsAndInvertsExactly) {
  const LabModelConstants c;
  const LabParams lp = ThesisLikeRig();
  optics::DistortionParams dp;
  dp.model = optics::DistortionModel::kThesisRadial;
  dp.k = lp[kK];
  dp.center_x_px = lp[kOAx];
  dp.center_y_px = lp[kOAy];
  const optics::Distortion optics_model(dp, lp[kFS] * 12e-3 / 2.2e-6);
  for (double x : {0.0, 400.0, 1310.0, 2592.0}) {
    for (double y : {0.0, 960.0, 1944.0}) {
      const double imaged[2] = {x, y};
      double corrected[2], back[2];
      CorrectedFromImagedPx(lp.data(), c, imaged, corrected);
      const Eigen::Vector2d ref = optics_model.IdealFromDistorted({x, y});
      EXPECT_NEAR(corrected[0], ref.x(), 1e-9);
      EXPECT_NEAR(corrected[1], ref.y(), 1e-9);
      ImagedFromCorrectedPx(lp.data(), c, corrected, back);
      EXPECT_NEAR(back[0], x, 1e-9);
      EXPECT_NEAR(back[1], y, 1e-9);
    }
  }
}

TEST(LabModel, InverseUndoesForward) {
  const LabModelConstants c;
  const LabParams lp = ThesisLikeRig();
  double worst = 0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 15; ++j) {
      const Eigen::Vector2d p(1024.0 * i / 20, 768.0 * j / 15);
      Eigen::Vector2d s, back;
      ASSERT_TRUE(ForwardImagedSensorPx(lp, c, p, &s));
      ASSERT_TRUE(InverseProjectorPx(lp, c, s, &back));
      worst = std::max(worst, (back - p).norm());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(LabModel, ScaleOfSensorPositionAndScreenDistanceIsUnobservable) {
  // docs/thesis-errata.md: scaling S_P and D_pl together leaves every sensor
  // position unchanged (a similarity about the projector pinhole), so the
  // derivative along (S_P, D_pl) is zero. Checked with Ceres jets, which the
  // issue-7 fit will use.
  using Jet = ceres::Jet<double, kLabParamCount>;
  const LabModelConstants c;
  const LabParams lp = ThesisLikeRig();
  Jet jp[kLabParamCount];
  for (int i = 0; i < kLabParamCount; ++i) jp[i] = Jet(lp[i], i);
  for (double u : {50.0, 512.0, 900.0}) {
    for (double v : {40.0, 700.0}) {
      Jet out[2];
      ASSERT_TRUE(ForwardImagedSensorPx<Jet>(jp, c, Jet(u), Jet(v), out));
      for (int k = 0; k < 2; ++k) {
        const double along = out[k].v[kSPx] * lp[kSPx] + out[k].v[kSPy] * lp[kSPy] + out[k].v[kSPz] * lp[kSPz] +
                             out[k].v[kDPl] * lp[kDPl];
        EXPECT_NEAR(along, 0.0, 1e-6 * out[k].v[kDPl] * lp[kDPl] + 1e-9);
        // A parameter that matters has a finite, non-zero derivative that
        // matches a central difference.
        LabParams plus = lp, minus = lp;
        plus[kThetaS] += 1e-7;
        minus[kThetaS] -= 1e-7;
        double a[2], b[2];
        ASSERT_TRUE(ForwardImagedSensorPx<double>(plus.data(), c, u, v, a));
        ASSERT_TRUE(ForwardImagedSensorPx<double>(minus.data(), c, u, v, b));
        EXPECT_NEAR(out[k].v[kThetaS], (a[k] - b[k]) / 2e-7, 1e-4 * std::fabs(out[k].v[kThetaS]) + 1e-3);
      }
    }
  }
}

TEST(LabModel, RejectsImpossibleParameters) {
  LabParams lp = ThesisLikeRig();
  lp[kDPl] = -1.0;
  EXPECT_THROW(ValidateLabParams(lp), std::invalid_argument);
  lp = ThesisLikeRig();
  lp[kPhiS] = std::nan("");
  EXPECT_THROW(ValidateLabParams(lp), std::invalid_argument);
  EXPECT_NO_THROW(ValidateLabParams(ThesisLikeRig()));
  // A ray parallel to or away from a screen tilted past the projection cone.
  const LabModelConstants c;
  lp = ThesisLikeRig();
  lp[kThetaPl] = 89.5 * kRadPerDeg;
  Eigen::Vector2d s;
  EXPECT_FALSE(ForwardIdealSensorPx(lp, c, {0.0, 384.0}, &s));
}

}  // namespace
}  // namespace starsim::calib
