// Fitting the lab model to centroids of a projected grid (calib/lab_calibration.h):
// Dzamba (2009) section 2.3.4, the cost Q of eq. 2.36 minimised over the lab
// parameters LP (eq. 2.37) under bounds, as the thesis did with fmincon —
// here with Ceres (Levenberg–Marquardt, automatic derivatives).
//
// The cost (eq. 2.36, Fig. 2.6): Q = Σ ‖I_real(i) − I_gen(i)‖² / l, with
// I_real the measured centroid corrected for the sensor distortion by
// eq. 2.21–2.25 (with the parameters being fitted) and I_gen the forward
// model's ideal position, eq. 2.1–2.20, both in detector pixels. Ceres
// minimises the whitened sum Σ eᵢᵀ Cᵢ⁻¹ eᵢ (Cᵢ the centroid covariance), which
// for equal Cᵢ = σ² I is l Q / σ²; the correction's Jacobian (1 + O(K r²),
// < 0.3 % here) is not carried into Cᵢ.
//
// Gauge (docs/thesis-errata.md): the projector → screen → sensor map of a plane is
// a homography; the 14 parameters over-describe it. Three directions are
// exactly unobservable: the common scale of S_P and D_pl, and F_P and F_S,
// each compensated by the sensor pose and the screen tilt (F_S is observable
// only through the normalisation of K's radius, which is weak). The fit holds
// them at given values (LabFitOptions::fixed, default D_pl, F_P, F_S at the
// initial guess: a tape-measured D_pl and the nominal focal lengths); the
// other parameters are then identifiable and have a covariance. The
// singular values of the column-normalised Jacobian over all model
// parameters (LabFitResult::identifiability) show the null directions. Star
// placement (what the simulator is for) does not depend on the gauge.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/lab_model.h"

namespace starsim::calib {

// The fit's parameter vector: the 14 thesis parameters (LabParam indices),
// then the extended model's 3 (kLabParamCount + LabExtParam).
constexpr int kLabFitParamCount = static_cast<int>(kLabParamCount) + static_cast<int>(kLabExtParamCount);
using LabFitParams = std::array<double, kLabFitParamCount>;
constexpr int kFitK1P = static_cast<int>(kLabParamCount) + static_cast<int>(kK1P);
constexpr int kFitK2P = static_cast<int>(kLabParamCount) + static_cast<int>(kK2P);
constexpr int kFitKappaPl = static_cast<int>(kLabParamCount) + static_cast<int>(kKappaPl);

const char* LabFitParamName(int index);
const char* LabFitParamUnit(int index);
LabFitParams CombineLabParams(const LabParams& lp, const LabExtParams& ext = {});
LabParams ThesisPart(const LabFitParams& p);
LabExtParams ExtPart(const LabFitParams& p);

enum class LabModelKind {
  kThesis,    // the 14 parameters of eq. 2.37
  kExtended,  // + projector k1_P, k2_P and screen curvature kappa_pl
};
int LabModelParamCount(LabModelKind kind);  // 14 or 17
const char* LabModelKindName(LabModelKind kind);  // "thesis-14", "extended-17"

// One calibration point: the projector pixel lit and where the sensor
// imaged it (the raw, distorted centroid).
struct LabPoint {
  Eigen::Vector2d projector_px;
  Eigen::Vector2d sensor_px;
  // Centroid covariance (px²); NaN = LabFitOptions::centroid_sigma_px² I.
  Eigen::Matrix2d cov_px2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct LabFitOptions {
  LabModelKind model = LabModelKind::kThesis;
  LabFitParams initial{};            // the coarse initial guess (extended entries 0 for the thesis model)
  LabFitParams lower{}, upper{};     // bounds on every parameter (DefaultLabBounds)
  std::vector<int> fixed = {kFP, kFS, kDPl};  // the gauge, held at `initial`
  double centroid_sigma_px = 0.05;   // for points without a covariance
  // Multiply the covariance by χ²/dof (when the centroid noise is not known).
  bool scale_covariance_by_residual = false;
  int multistarts = 0;               // extra starts drawn around `initial` inside the bounds
  double multistart_fraction = 0.3;  // of each free parameter's bound half-width
  uint64_t seed = 1;
  int max_iterations = 200;
  // Converge first on this many evenly spread points, then polish on all
  // (0 = all points from the start); used when there are > 2× as many.
  int coarse_points = 40;
  double bound_tolerance = 1e-6;     // a parameter within this fraction of its range of a bound is "on" it
  bool compute_covariance = true;   // and the identifiability analysis
  // The 14-parameter model's covariance from ceres::Covariance (DENSE_SVD in
  // the gauge's tangent space); false: from our SVD of the Jacobian, as the
  // extended model always is. The two agree to 1e-6 (calib/lab_calibration_test).
  bool ceres_covariance = true;
  std::string source = "lab calibration";  // names the input in error messages
};

// Bounds around a coarse guess, wide enough for a hand-set-up rig: F_P, F_S
// in [0.8, 1.25]; S_P ± 0.2 m; sensor angles ± 15°; screen tilts ± 20°; D_pl
// × [0.7, 1.4]; OA anywhere on the detector; |K| <= 0.5; |k1_P|, |k2_P| <= 0.5;
// |kappa_pl| <= 0.2 / m (R >= 5 m).
void SetDefaultLabBounds(const LabModelConstants& c, LabFitOptions* options);

struct LabIdentifiability {
  std::vector<int> params;            // the model's parameters (columns), fit order
  Eigen::VectorXd singular_values;    // of the whitened Jacobian with unit-norm columns, descending
  Eigen::MatrixXd right_vectors;      // columns: the singular vectors in normalised-column units
  int rank = 0;                       // singular values above 1e-5 × the largest
  std::vector<std::string> null_space;  // "0.57 S_Px + 0.19 S_Py + ... + 0.58 D_pl" per null direction
  double free_condition_number = 0;   // of the gauge-fixed (free-parameter) normalised Jacobian
  Eigen::VectorXd column_norms;       // of the whitened Jacobian
  Eigen::MatrixXd normalised_jacobian;
};

struct LabFitResult {
  LabModelKind model = LabModelKind::kThesis;
  LabFitParams params{};
  bool converged = false;
  std::string message;                 // Ceres's report or why it failed
  int iterations = 0;
  double seconds = 0;
  int points = 0;
  int free_params = 0;
  // Residuals at the solution, eq. 2.36 (corrected centroid − model), detector px.
  double cost_q_px2 = 0;               // Q
  double rms_px = 0;
  double mean_angle_rad = 0, rms_angle_rad = 0, max_angle_rad = 0;  // angle between the two sensor rays
  std::vector<Eigen::Vector2d> residual_px;
  std::vector<double> residual_angle_rad;
  double chi2 = 0;                     // Σ eᵀ C⁻¹ e
  int dof = 0;                         // 2 l − free parameters
  // Covariance of all 17 entries (fixed and unused ones 0), parameter units.
  bool covariance_ok = false;
  Eigen::MatrixXd covariance;
  LabFitParams sigma{};
  LabIdentifiability identifiability;
  std::vector<int> on_bound;           // free parameters that ended on a bound
  // Multi-start: how many starts reached the best cost (within 1e-6 relative
  // + 1e-9 absolute) and the largest difference in predicted sensor position
  // between those and the best over the points, px.
  int starts = 1, starts_at_best = 1;
  double start_spread_px = 0;
};

// Fits the model. Throws InputError (naming options.source) for too few
// points for the free parameters, non-finite or duplicate inputs, an initial
// guess outside the bounds or for which the points miss the screen, a fixed
// parameter index out of range. A fit that does not converge or ends on a
// bound is returned with converged / on_bound set: RequireUsableFit turns it
// into an error with advice.
LabFitResult FitLabModel(const std::vector<LabPoint>& points, const LabModelConstants& c,
                         const LabFitOptions& options);

// Throws InputError explaining what to change when the fit did not converge,
// ended on a bound, or has no covariance.
void RequireUsableFit(const LabFitResult& fit, const LabFitOptions& options);

// The model of a fit (double): forward (projector px → imaged sensor px) and
// inverse (imaged sensor px → projector px).
bool PredictSensorPx(LabModelKind kind, const LabFitParams& p, const LabModelConstants& c,
                     const Eigen::Vector2d& projector_px, Eigen::Vector2d* sensor_px);
bool PredictProjectorPx(LabModelKind kind, const LabFitParams& p, const LabModelConstants& c,
                        const Eigen::Vector2d& sensor_px, Eigen::Vector2d* projector_px);

// Jacobian of the predicted sensor position (2 × 17) with respect to the
// parameters, and the 2 × 2 covariance of a prediction from a fit's covariance.
Eigen::Matrix<double, 2, kLabFitParamCount> PredictionJacobian(LabModelKind kind, const LabFitParams& p,
                                                               const LabModelConstants& c,
                                                               const Eigen::Vector2d& projector_px);
Eigen::Matrix2d PredictionCovariance(const LabFitResult& fit, const LabModelConstants& c,
                                     const Eigen::Vector2d& projector_px);

// The point of `truth`'s gauge orbit with the fit's fixed parameters at
// gauge_values: a noise-free fit of the model to truth's own predictions over
// a dense grid (exact for the exact gauge directions; tests compare fitted
// parameters with this, not with the raw truth).
LabFitParams ProjectToGauge(LabModelKind kind, const LabFitParams& truth, const LabModelConstants& c,
                            const std::vector<int>& fixed, const LabFitParams& gauge_values);

}  // namespace starsim::calib
