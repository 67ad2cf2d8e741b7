// Celestial directions and the sensor attitude (sim/attitude.h).
//
// ICRS unit vectors: u = (cos δ cos α, cos δ sin α, sin δ).
// The attitude is R_sensor_from_icrs: u_sensor = R_sensor_from_icrs u_icrs
// (a passive rotation: it re-expresses a fixed direction in sensor axes). Its
// rows are the sensor axes written in ICRS. The quaternion
// q_sensor_from_icrs is Hamilton, scalar first (w, x, y, z), and rotates the
// same way: u_sensor = q u_icrs q*.
//
// Roll convention (as plate solvers report a position angle): with east
// e = (−sin α, cos α, 0) and north n = b × e at the boresight b, roll is the
// angle of the image +y axis (down the rows) measured from celestial north
// through east:
//     y_sensor = cos(roll) n + sin(roll) e,   z_sensor = b,
//     x_sensor = y_sensor × z_sensor = cos(roll) e − sin(roll) n.
// So at roll 0 north is down the rows and east along +x; the sky is seen, not
// mirrored. At the poles e follows the α limit above.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/catalog.h"

namespace starsim::sim {

// UnitVectorFromRaDec is in sim/catalog.h.
// RA in [0, 2π), Dec in [−π/2, π/2].
void RaDecFromUnitVector(const Eigen::Vector3d& u, double* ra_rad, double* dec_rad);
double AngleBetweenRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

class Attitude {
 public:
  static Attitude FromRaDecRoll(double ra_rad, double dec_rad, double roll_rad);
  static Attitude FromQuaternionWxyz(double w, double x, double y, double z);
  static Attitude FromRotation(const Eigen::Matrix3d& R_sensor_from_icrs);

  const Eigen::Matrix3d& R_sensor_from_icrs() const { return R_sensor_from_icrs_; }
  Eigen::Quaterniond q_sensor_from_icrs() const;  // w >= 0
  Eigen::Vector3d boresight_icrs() const { return R_sensor_from_icrs_.row(2).transpose(); }
  void ToRaDecRoll(double* ra_rad, double* dec_rad, double* roll_rad) const;

 private:
  explicit Attitude(const Eigen::Matrix3d& R) : R_sensor_from_icrs_(R) {}
  Eigen::Matrix3d R_sensor_from_icrs_;
};

}  // namespace starsim::sim
