// Attitude from matched star vectors: Wahba's problem (calib/attitude.h).
//
// Given unit vectors b_i measured in the sensor frame and their catalog
// directions r_i (ICRS), find R_sensor_from_icrs minimising
//     L(A) = ½ Σ a_i |b_i − A r_i|²,   a_i = 1 / σ_i²
// (Markley & Mortari 2000, docs/references.md). Two solvers give the same optimum:
//   kSvd         B = Σ a_i b_i r_iᵀ = U S Vᵀ, A = U diag(1, 1, det U det V) Vᵀ;
//   kDavenportQ  the eigenvector of the largest eigenvalue of Davenport's K.
//
// Covariance. Write the estimate as A_est = exp([φ×]) A_true, φ the small
// rotation in the sensor frame. Linearising the loss, φ = −H⁻¹ Σ a_i [b_i×]ᵀ n_i
// with H = Σ a_i (I − b_i b_iᵀ), so
//     Cov φ = H⁻¹ (Σ a_i² [b_i×]ᵀ C_i [b_i×]) H⁻¹,
// C_i the covariance of the measured direction (rank 2, tangent plane). With
// isotropic C_i = σ_i² (I − b_i b_iᵀ) this is the QUEST covariance
// [Σ σ_i⁻² (I − b_i b_iᵀ)]⁻¹; the sandwich form stays right when C_i is not
// isotropic (the pixel-to-angle map is anisotropic off axis, and the x and y
// centroid errors differ).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "optics/camera.h"

namespace starsim::calib {

struct VectorObservation {
  Eigen::Vector3d b_sensor = Eigen::Vector3d::UnitZ();  // measured, unit
  Eigen::Vector3d r_icrs = Eigen::Vector3d::UnitZ();    // catalog, unit
  Eigen::Matrix3d cov_rad2 = Eigen::Matrix3d::Zero();   // of b_sensor; zero = unknown (weight 1)
};

enum class WahbaSolver { kSvd, kDavenportQ };

struct AttitudeSolution {
  bool ok = false;
  std::string message;  // why it failed, empty when ok
  Eigen::Matrix3d R_sensor_from_icrs = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond q_sensor_from_icrs = Eigen::Quaterniond::Identity();  // Hamilton, w >= 0
  Eigen::Matrix3d cov_rad2 = Eigen::Matrix3d::Zero();  // of φ, sensor frame
  int stars_used = 0;
  double loss = 0;                                     // L at the optimum
};

// Fails (ok = false, message set) with fewer than 2 stars, non-finite or
// non-unit vectors, or collinear stars (roll about their axis unobservable).
AttitudeSolution SolveWahba(const std::vector<VectorObservation>& observations,
                            WahbaSolver solver = WahbaSolver::kSvd);

// φ with A_est = exp([φ×]) A_true, radians, sensor frame.
Eigen::Vector3d AttitudeErrorRad(const Eigen::Matrix3d& R_est_sensor_from_icrs,
                                 const Eigen::Matrix3d& R_true_sensor_from_icrs);

// Normalised estimation error squared φᵀ Cov⁻¹ φ (χ² with 3 dof when consistent).
double AttitudeNees(const AttitudeSolution& solution, const Eigen::Matrix3d& R_true_sensor_from_icrs);

// The unit direction of a centroid and its covariance C = J Σ_px Jᵀ, with J
// the Jacobian of Camera::SensorDirectionFromPixel (central differences).
VectorObservation ObservationFromCentroid(const optics::Camera& camera, const Eigen::Vector2d& p_px,
                                          const Eigen::Matrix2d& cov_px2, const Eigen::Vector3d& r_icrs);

}  // namespace starsim::calib
