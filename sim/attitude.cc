#include "sim/attitude.h"

#include <algorithm>
#include <cmath>

namespace starsim::sim {
namespace {

void EastNorth(double ra_rad, const Eigen::Vector3d& b, Eigen::Vector3d* e, Eigen::Vector3d* n) {
  *e = Eigen::Vector3d(-std::sin(ra_rad), std::cos(ra_rad), 0.0);
  *n = b.cross(*e);
}

}  // namespace

void RaDecFromUnitVector(const Eigen::Vector3d& u, double* ra_rad, double* dec_rad) {
  double ra = std::atan2(u.y(), u.x());
  if (ra < 0.0) ra += 2.0 * M_PI;
  if (ra >= 2.0 * M_PI) ra -= 2.0 * M_PI;
  *ra_rad = ra;
  *dec_rad = std::atan2(u.z(), std::hypot(u.x(), u.y()));
}

double AngleBetweenRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Attitude Attitude::FromRaDecRoll(double ra_rad, double dec_rad, double roll_rad) {
  const Eigen::Vector3d b = UnitVectorFromRaDec(ra_rad, dec_rad);
  Eigen::Vector3d e, n;
  EastNorth(ra_rad, b, &e, &n);
  const double c = std::cos(roll_rad), s = std::sin(roll_rad);
  Eigen::Matrix3d R;
  R.row(0) = (c * e - s * n).transpose();
  R.row(1) = (c * n + s * e).transpose();
  R.row(2) = b.transpose();
  return Attitude(R);
}

Attitude Attitude::FromQuaternionWxyz(double w, double x, double y, double z) {
  return Attitude(Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix());
}

Attitude Attitude::FromRotation(const Eigen::Matrix3d& R_sensor_from_icrs) {
  return Attitude(R_sensor_from_icrs);
}

Eigen::Quaterniond Attitude::q_sensor_from_icrs() const {
  Eigen::Quaterniond q(R_sensor_from_icrs_);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

void Attitude::ToRaDecRoll(double* ra_rad, double* dec_rad, double* roll_rad) const {
  const Eigen::Vector3d b = boresight_icrs();
  RaDecFromUnitVector(b, ra_rad, dec_rad);
  Eigen::Vector3d e, n;
  EastNorth(*ra_rad, b, &e, &n);
  const Eigen::Vector3d y_axis = R_sensor_from_icrs_.row(1).transpose();
  double roll = std::atan2(y_axis.dot(e), y_axis.dot(n));
  if (roll < 0.0) roll += 2.0 * M_PI;
  *roll_rad = roll;
}

}  // namespace starsim::sim
