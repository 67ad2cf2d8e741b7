#include "calib/attitude.h"

#include <cmath>

#include <Eigen/Dense>

namespace starsim::calib {

namespace {

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

double Weight(const VectorObservation& o) {
  const double var = 0.5 * o.cov_rad2.trace();  // per tangent axis
  return var > 0 ? 1.0 / var : 1.0;
}

AttitudeSolution Failed(const std::string& why, int n) {
  AttitudeSolution s;
  s.ok = false;
  s.message = why;
  s.stars_used = n;
  return s;
}

Eigen::Matrix3d SolveSvd(const Eigen::Matrix3d& b) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  const Eigen::Vector3d d(1, 1, u.determinant() * v.determinant());
  return u * d.asDiagonal() * v.transpose();
}

// Davenport's q-method (Markley & Mortari 2000): K from B, the eigenvector
// (q_vec, q4) of its largest eigenvalue, A(q) = (q4² − |q|²) I + 2 q qᵀ − 2 q4 [q×].
Eigen::Matrix3d SolveDavenport(const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d s = b + b.transpose();
  const Eigen::Vector3d z(b(1, 2) - b(2, 1), b(2, 0) - b(0, 2), b(0, 1) - b(1, 0));
  const double sigma = b.trace();
  Eigen::Matrix4d k;
  k.topLeftCorner<3, 3>() = s - sigma * Eigen::Matrix3d::Identity();
  k.topRightCorner<3, 1>() = z;
  k.bottomLeftCorner<1, 3>() = z.transpose();
  k(3, 3) = sigma;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(k);
  const Eigen::Vector4d q = eig.eigenvectors().col(3);  // eigenvalues ascending
  const Eigen::Vector3d qv = q.head<3>();
  const double q4 = q[3];
  return (q4 * q4 - qv.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * qv * qv.transpose() - 2.0 * q4 * Cross(qv);
}

}  // namespace

AttitudeSolution SolveWahba(const std::vector<VectorObservation>& obs, WahbaSolver solver) {
  const int n = static_cast<int>(obs.size());
  if (n < 2) return Failed("need at least 2 matched stars for an attitude (got " + std::to_string(n) + ")", n);
  Eigen::Matrix3d b = Eigen::Matrix3d::Zero();
  double weight_sum = 0;
  for (const VectorObservation& o : obs) {
    if (!o.b_sensor.allFinite() || !o.r_icrs.allFinite() || !o.cov_rad2.allFinite()) {
      return Failed("non-finite star vector or covariance", n);
    }
    if (std::fabs(o.b_sensor.norm() - 1) > 1e-6 || std::fabs(o.r_icrs.norm() - 1) > 1e-6) {
      return Failed("star vectors must be unit vectors", n);
    }
    const double a = Weight(o);
    b += a * o.b_sensor * o.r_icrs.transpose();
    weight_sum += a;
  }
  AttitudeSolution s;
  s.R_sensor_from_icrs = solver == WahbaSolver::kSvd ? SolveSvd(b) : SolveDavenport(b);
  s.stars_used = n;
  // Covariance (sandwich, see header) about the measured vectors.
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero(), m = Eigen::Matrix3d::Zero();
  bool have_cov = true;
  for (const VectorObservation& o : obs) {
    const double a = Weight(o);
    const Eigen::Vector3d bi = s.R_sensor_from_icrs * o.r_icrs;
    h += a * (Eigen::Matrix3d::Identity() - bi * bi.transpose());
    const Eigen::Matrix3d c = Cross(bi);
    m += a * a * c.transpose() * o.cov_rad2 * c;
    have_cov = have_cov && o.cov_rad2.trace() > 0;
    s.loss += 0.5 * a * (o.b_sensor - s.R_sensor_from_icrs * o.r_icrs).squaredNorm();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> he(h);
  if (!(he.eigenvalues()[0] > 1e-10 * he.eigenvalues()[2])) {
    return Failed("matched stars are (nearly) collinear: rotation about their common axis is unobservable", n);
  }
  const Eigen::Matrix3d hinv = h.inverse();
  s.cov_rad2 = have_cov ? Eigen::Matrix3d(hinv * m * hinv) : Eigen::Matrix3d(hinv);
  s.q_sensor_from_icrs = Eigen::Quaterniond(s.R_sensor_from_icrs).normalized();
  if (s.q_sensor_from_icrs.w() < 0) s.q_sensor_from_icrs.coeffs() *= -1.0;
  s.ok = true;
  (void)weight_sum;
  return s;
}

Eigen::Vector3d AttitudeErrorRad(const Eigen::Matrix3d& r_est, const Eigen::Matrix3d& r_true) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(r_est * r_true.transpose()));
  return aa.angle() * aa.axis();
}

double AttitudeNees(const AttitudeSolution& s, const Eigen::Matrix3d& r_true) {
  const Eigen::Vector3d phi = AttitudeErrorRad(s.R_sensor_from_icrs, r_true);
  return phi.dot(s.cov_rad2.ldlt().solve(phi));
}

VectorObservation ObservationFromCentroid(const optics::Camera& camera, const Eigen::Vector2d& p_px,
                                          const Eigen::Matrix2d& cov_px2, const Eigen::Vector3d& r_icrs) {
  constexpr double kStep = 1e-3;
  auto dir = [&](const Eigen::Vector2d& p) { return Eigen::Vector3d(camera.SensorDirectionFromPixel(p).normalized()); };
  Eigen::Matrix<double, 3, 2> j;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d[k] = kStep;
    j.col(k) = (dir(p_px + d) - dir(p_px - d)) / (2 * kStep);
  }
  VectorObservation o;
  o.b_sensor = dir(p_px);
  o.r_icrs = r_icrs.normalized();
  o.cov_rad2 = cov_px2.allFinite() ? Eigen::Matrix3d(j * cov_px2 * j.transpose()) : Eigen::Matrix3d::Zero();
  return o;
}

}  // namespace starsim::calib
