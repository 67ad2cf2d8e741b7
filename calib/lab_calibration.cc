#include "calib/lab_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/jet.h>
#include <ceres/manifold.h>
#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "core/errors.h"
#include "core/random.h"
#include "core/units.h"

namespace starsim::calib {
namespace {

constexpr uint64_t kMultistartStream = 0x4C414246u;  // "LABF"

// The whitened residuals of eq. 2.36 for every point, one cost function for
// all of them so that the rotation and the screen normal are evaluated once
// per evaluation (LabGeometry). N = 14 (thesis) or 17 (extended).
template <int N>
struct GridCost {
  const std::vector<LabPoint>* points;
  std::vector<Eigen::Matrix2d> whiten;  // W with Wᵀ W = C⁻¹
  LabModelConstants c;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    const T* ext = N == kLabFitParamCount ? p + kLabParamCount : nullptr;
    const LabGeometry<T> g(p, c, ext);
    for (size_t i = 0; i < points->size(); ++i) {
      const LabPoint& pt = (*points)[i];
      T ideal[2];
      if (!ForwardIdealSensorPx(g, T(pt.projector_px.x()), T(pt.projector_px.y()), ideal)) return false;
      const T meas[2] = {T(pt.sensor_px.x()), T(pt.sensor_px.y())};
      T corr[2];
      CorrectedFromImagedPx(p, c, meas, corr);  // Fig. 2.6: compare in the corrected image
      const T e0 = corr[0] - ideal[0], e1 = corr[1] - ideal[1];
      const Eigen::Matrix2d& w = whiten[i];
      r[2 * i] = w(0, 0) * e0 + w(0, 1) * e1;
      r[2 * i + 1] = w(1, 0) * e0 + w(1, 1) * e1;
    }
    return true;
  }
};

template <int N>
ceres::CostFunction* MakeCost(const std::vector<LabPoint>& points, const std::vector<Eigen::Matrix2d>& whiten,
                              const LabModelConstants& c) {
  auto* f = new GridCost<N>{&points, whiten, c};
  return new ceres::AutoDiffCostFunction<GridCost<N>, ceres::DYNAMIC, N>(f, static_cast<int>(2 * points.size()));
}

struct SolveOutcome {
  LabFitParams params{};
  double cost = std::numeric_limits<double>::infinity();  // Ceres's ½ Σ r²
  bool converged = false;
  int iterations = 0;
  std::string message;
};

std::vector<int> FreeParams(int n, const std::vector<int>& fixed) {
  std::vector<int> free;
  for (int i = 0; i < n; ++i) {
    if (std::find(fixed.begin(), fixed.end(), i) == fixed.end()) free.push_back(i);
  }
  return free;
}

std::vector<int> FixedInModel(int n, const std::vector<int>& fixed) {
  std::vector<int> out;
  for (int i : fixed) {
    if (i < n && std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

SolveOutcome Solve(const std::vector<LabPoint>& points, const std::vector<Eigen::Matrix2d>& whiten,
                   const LabModelConstants& c, const LabFitOptions& o, const LabFitParams& start,
                   std::unique_ptr<ceres::Problem>* keep_problem) {
  const int n = LabModelParamCount(o.model);
  SolveOutcome out;
  out.params = start;
  auto problem = std::make_unique<ceres::Problem>();
  ceres::CostFunction* cost =
      n == kLabParamCount ? MakeCost<kLabParamCount>(points, whiten, c) : MakeCost<kLabFitParamCount>(points, whiten, c);
  double* x = out.params.data();
  problem->AddResidualBlock(cost, nullptr, x);
  const std::vector<int> fixed = FixedInModel(n, o.fixed);
  if (!fixed.empty()) problem->SetManifold(x, new ceres::SubsetManifold(n, fixed));
  for (int i = 0; i < n; ++i) {
    problem->SetParameterLowerBound(x, i, o.lower[static_cast<size_t>(i)]);
    problem->SetParameterUpperBound(x, i, o.upper[static_cast<size_t>(i)]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  // Start as Gauss–Newton: the default radius (1e4) holds the OA step back
  // and costs ~6 iterations per stage; a failed step still shrinks it.
  so.initial_trust_region_radius = 1e10;
  so.function_tolerance = 1e-8;  // |Δcost|/cost: a step that changes χ² by 1e-8 χ² moves no parameter by a visible part of σ
  so.gradient_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem.get(), &summary);
  out.cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
  out.iterations = static_cast<int>(summary.iterations.size());
  out.message = summary.message;
  if (keep_problem) *keep_problem = std::move(problem);
  return out;
}

// The residual of point i in detector pixels (eq. 2.36) and the angle
// between the two sensor rays (the fitted sensor model's pinhole).
bool PointResidual(LabModelKind kind, const LabFitParams& p, const LabModelConstants& c, const LabPoint& pt,
                   Eigen::Vector2d* e_px, double* angle_rad) {
  const double* ext = kind == LabModelKind::kExtended ? p.data() + kLabParamCount : nullptr;
  double ideal[2], corr[2];
  if (!ForwardIdealSensorPx<double>(p.data(), c, pt.projector_px.x(), pt.projector_px.y(), ideal, ext)) return false;
  CorrectedFromImagedPx(p.data(), c, pt.sensor_px.data(), corr);
  *e_px = Eigen::Vector2d(corr[0] - ideal[0], corr[1] - ideal[1]);
  const double f = lab_detail::SensorFocalPx(p.data(), c);
  const Eigen::Vector3d a((corr[0] - 0.5 * c.sensor_width_px) / f, (corr[1] - 0.5 * c.sensor_height_px) / f, 1.0);
  const Eigen::Vector3d b((ideal[0] - 0.5 * c.sensor_width_px) / f, (ideal[1] - 0.5 * c.sensor_height_px) / f, 1.0);
  *angle_rad = std::atan2(a.cross(b).norm(), a.dot(b));
  return true;
}

std::string Describe(const Eigen::VectorXd& v, const std::vector<int>& params) {
  std::ostringstream os;
  os.precision(2);
  bool first = true;
  const double sign = v.cwiseAbs().maxCoeff() == v.maxCoeff() ? 1.0 : -1.0;
  for (int k = 0; k < v.size(); ++k) {
    const double a = sign * v[k];
    if (std::fabs(a) < 0.1) continue;
    os << (first ? (a < 0 ? "-" : "") : (a < 0 ? " - " : " + ")) << std::fixed << std::fabs(a) << " "
       << LabFitParamName(params[static_cast<size_t>(k)]);
    first = false;
  }
  return os.str();
}

LabIdentifiability Identify(ceres::CostFunction* cost, const LabFitParams& p, int n, int rows,
                            const std::vector<int>& fixed) {
  LabIdentifiability id;
  std::vector<double> residuals(static_cast<size_t>(rows));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(rows, n);
  const double* params[] = {p.data()};
  double* jacs[] = {jac.data()};
  if (!cost->Evaluate(params, residuals.data(), jacs)) return id;
  Eigen::MatrixXd j = jac;
  id.column_norms = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    id.params.push_back(k);
    const double norm = j.col(k).norm();
    id.column_norms[k] = norm;
    if (norm > 0) j.col(k) /= norm;
  }
  id.normalised_jacobian = j;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinV);
  id.singular_values = svd.singularValues();
  id.right_vectors = svd.matrixV();
  const double smax = id.singular_values.size() ? id.singular_values[0] : 0.0;
  for (int k = 0; k < id.singular_values.size(); ++k) id.rank += id.singular_values[k] > 1e-5 * smax;
  for (int k = id.rank; k < n; ++k) id.null_space.push_back(Describe(id.right_vectors.col(k), id.params));
  const std::vector<int> free = FreeParams(n, fixed);
  Eigen::MatrixXd jf(rows, static_cast<int>(free.size()));
  for (size_t k = 0; k < free.size(); ++k) jf.col(static_cast<int>(k)) = j.col(free[k]);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_free(jf);
  const auto& s = svd_free.singularValues();
  id.free_condition_number = s.size() && s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
  return id;
}

// (JᵀJ)⁻¹ over the free columns, from the normalised Jacobian's SVD;
// false when it is singular to working precision.
bool FreeCovariance(const LabIdentifiability& id, const std::vector<int>& free, Eigen::MatrixXd* cov) {
  const Eigen::MatrixXd& j = id.normalised_jacobian;
  Eigen::MatrixXd jf(j.rows(), static_cast<int>(free.size()));
  for (size_t k = 0; k < free.size(); ++k) jf.col(static_cast<int>(k)) = j.col(free[k]);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jf, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s.size() > 0 && s[s.size() - 1] > 1e-12 * s[0])) return false;
  const Eigen::MatrixXd cn = svd.matrixV() * s.cwiseInverse().cwiseAbs2().asDiagonal() * svd.matrixV().transpose();
  for (size_t a = 0; a < free.size(); ++a) {
    for (size_t b = 0; b < free.size(); ++b) {
      (*cov)(free[a], free[b]) = cn(static_cast<int>(a), static_cast<int>(b)) /
                                 (id.column_norms[free[a]] * id.column_norms[free[b]]);
    }
  }
  return cov->allFinite();
}

void CheckInputs(const std::vector<LabPoint>& points, const LabModelConstants& c, const LabFitOptions& o) {
  const int n = LabModelParamCount(o.model);
  for (int i : o.fixed) {
    if (i < 0 || i >= kLabFitParamCount) {
      throw InputError(o.source, "fixed", "parameter index out of range", std::to_string(i),
                       "0.." + std::to_string(kLabFitParamCount - 1));
    }
  }
  const int free = static_cast<int>(FreeParams(n, o.fixed).size());
  const int need = free / 2 + 1;  // 2 l > free: at least one degree of freedom left
  if (static_cast<int>(points.size()) < need) {
    throw InputError(o.source, "points",
                     "too few calibration points for the " + std::to_string(free) + " free parameters of the " +
                         LabModelKindName(o.model) + " model (each point gives 2 equations); project a denser grid",
                     std::to_string(points.size()), ">= " + std::to_string(need) + " (the thesis used 48-300)");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.projector_px.allFinite() || !p.sensor_px.allFinite()) {
      throw InputError(o.source, "points[" + std::to_string(i) + "]", "not finite",
                       FormatValue(p.projector_px.x()) + ", " + FormatValue(p.projector_px.y()) + " -> " +
                           FormatValue(p.sensor_px.x()) + ", " + FormatValue(p.sensor_px.y()),
                       "finite pixel positions");
    }
    if (p.cov_px2.allFinite() && !(p.cov_px2.determinant() > 0 && p.cov_px2(0, 0) > 0)) {
      throw InputError(o.source, "points[" + std::to_string(i) + "].cov_px2", "not positive definite",
                       FormatValue(p.cov_px2(0, 0)) + ", " + FormatValue(p.cov_px2(1, 1)), "a centroid covariance");
    }
  }
  if (!(o.centroid_sigma_px > 0 && std::isfinite(o.centroid_sigma_px))) {
    throw InputError(o.source, "centroid_sigma_px", "out of range", FormatValue(o.centroid_sigma_px), "(0, inf) px");
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (!(o.lower[k] <= o.initial[k] && o.initial[k] <= o.upper[k])) {
      throw InputError(o.source, std::string("initial.") + LabFitParamName(i), "outside its bounds",
                       FormatValue(o.initial[k]), "[" + FormatValue(o.lower[k]) + ", " + FormatValue(o.upper[k]) + "]");
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    LabPoint pt = points[i];
    Eigen::Vector2d e;
    double a;
    if (!PointResidual(o.model, o.initial, c, pt, &e, &a)) {
      throw InputError(o.source, "initial",
                       "with the initial guess, projector point " + std::to_string(i) +
                           " misses the screen or lands behind the sensor; give a closer coarse guess",
                       FormatValue(pt.projector_px.x()) + ", " + FormatValue(pt.projector_px.y()),
                       "a guess that puts every point in front of the sensor");
    }
  }
}

std::vector<Eigen::Matrix2d> Whitening(const std::vector<LabPoint>& points, double sigma_px) {
  std::vector<Eigen::Matrix2d> w;
  w.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Matrix2d cov = p.cov_px2.allFinite() ? p.cov_px2 : Eigen::Matrix2d(sigma_px * sigma_px * Eigen::Matrix2d::Identity());
    const Eigen::Matrix2d l = cov.llt().matrixL();
    w.push_back(l.inverse());
  }
  return w;
}


// Coarse to fine: converge on an evenly thinned subset first (a fraction
// of the cost per iteration), then polish on every point from there (a
// few iterations). Staged from the coarse guess: first with the distortion
// centre and the extended terms held (OA is weakly tied to the data when K
// is small, and an early free OA can wander down the K–OA valley), then all
// free.
struct CoarseToFine {
  const std::vector<LabPoint>* points = nullptr;
  const std::vector<Eigen::Matrix2d>* whiten = nullptr;
  std::vector<LabPoint> subset;  // thin: the thinned points, else empty
  std::vector<Eigen::Matrix2d> subset_whiten;
  bool thin = false;
  LabFitOptions staged;  // o with OA and the extended terms held
};

// Kept at its address while any of its problems lives (the costs point into it).
void MakeCoarseToFine(const std::vector<LabPoint>& points, const std::vector<Eigen::Matrix2d>& whiten,
                      const LabFitOptions& o, size_t free_count, CoarseToFine* f) {
  f->points = &points, f->whiten = &whiten;
  f->thin = o.coarse_points > 0 && static_cast<int>(points.size()) > 2 * o.coarse_points &&
            o.coarse_points >= static_cast<int>(free_count);
  if (f->thin) {
    const double step = static_cast<double>(points.size()) / o.coarse_points;
    for (int k = 0; k < o.coarse_points; ++k) {
      const auto i = static_cast<size_t>(k * step);
      f->subset.push_back(points[i]);
      f->subset_whiten.push_back(whiten[i]);
    }
  }
  f->staged = o;
  for (int i : {static_cast<int>(kOAx), static_cast<int>(kOAy), kFitK1P, kFitK2P, kFitKappaPl}) f->staged.fixed.push_back(i);
}

// One fit from start, staged and coarse to fine; keep receives the final problem.
SolveOutcome SolveFrom(const CoarseToFine& f, const LabModelConstants& c, const LabFitOptions& o,
                       const LabFitParams& start, std::unique_ptr<ceres::Problem>* keep) {
  LabFitParams from = start;
  const SolveOutcome first = f.thin ? Solve(f.subset, f.subset_whiten, c, f.staged, from, nullptr)
                                    : Solve(*f.points, *f.whiten, c, f.staged, from, nullptr);
  if (first.converged) from = first.params;
  if (f.thin) {
    const SolveOutcome coarse = Solve(f.subset, f.subset_whiten, c, o, from, nullptr);
    if (coarse.converged) from = coarse.params;
  }
  SolveOutcome out = Solve(*f.points, *f.whiten, c, o, from, keep);
  return out;
}

// The fit from o.initial and from o.multistarts random starts about it;
// returns the best (its problem in problem) and lists every start's
// outcome in starts (a start off the screen counts as failed).
SolveOutcome MultiStartFit(const CoarseToFine& f, const LabModelConstants& c, const LabFitOptions& o,
                           const std::vector<int>& free, std::vector<SolveOutcome>* starts,
                           std::unique_ptr<ceres::Problem>* problem) {
  SolveOutcome best = SolveFrom(f, c, o, o.initial, problem);
  starts->push_back(best);
  const CounterRng rng(o.seed, kMultistartStream);
  for (int s = 0; s < o.multistarts; ++s) {
    LabFitParams start = o.initial;
    auto draws = rng.At(0, static_cast<uint64_t>(s), 0);
    for (int i : free) {
      const auto k = static_cast<size_t>(i);
      const double half = 0.5 * (o.upper[k] - o.lower[k]);
      start[k] = std::clamp(o.initial[k] + o.multistart_fraction * half * (2.0 * draws.Uniform() - 1.0), o.lower[k], o.upper[k]);
    }
    bool ok = true;
    for (const auto& pt : *f.points) {
      Eigen::Vector2d e;
      double a;
      ok = ok && PointResidual(o.model, start, c, pt, &e, &a);
    }
    if (!ok) {
      starts->push_back({});
      continue;
    }
    std::unique_ptr<ceres::Problem> p;
    SolveOutcome out = SolveFrom(f, c, o, start, &p);
    starts->push_back(out);
    if (out.converged && out.cost < best.cost * (1 - 1e-9)) {
      best = out;
      *problem = std::move(p);
    }
  }
  return best;
}

// Per-point residuals of r->params, their cost (eq. 2.36) and angle statistics.
void FillResidualStats(const std::vector<LabPoint>& points, const LabModelConstants& c, const LabFitOptions& o,
                       LabFitResult* r) {
  double sum_e2 = 0, sum_a = 0, sum_a2 = 0;
  for (const auto& pt : points) {
    Eigen::Vector2d e;
    double a = 0;
    if (!PointResidual(o.model, r->params, c, pt, &e, &a)) e.setConstant(std::numeric_limits<double>::quiet_NaN());
    r->residual_px.push_back(e);
    r->residual_angle_rad.push_back(a);
    sum_e2 += e.squaredNorm();
    sum_a += a;
    sum_a2 += a * a;
    r->max_angle_rad = std::max(r->max_angle_rad, a);
  }
  r->cost_q_px2 = sum_e2 / r->points;  // eq. 2.36
  r->rms_px = std::sqrt(r->cost_q_px2);
  r->mean_angle_rad = sum_a / r->points;
  r->rms_angle_rad = std::sqrt(sum_a2 / r->points);
}

// Multi-start agreement: the starts that reached the best cost, and how
// far apart their models put the points.
void FillStartAgreement(const std::vector<SolveOutcome>& starts, const SolveOutcome& best,
                        const std::vector<LabPoint>& points, const LabModelConstants& c, const LabFitOptions& o,
                        LabFitResult* r) {
  r->starts = static_cast<int>(starts.size());
  r->starts_at_best = 0;
  for (const auto& s : starts) {
    if (!(s.converged && s.cost <= best.cost * (1 + 1e-6) + 1e-9)) continue;
    ++r->starts_at_best;
    for (const auto& pt : points) {
      Eigen::Vector2d a, b;
      if (PredictSensorPx(o.model, s.params, c, pt.projector_px, &a) &&
          PredictSensorPx(o.model, best.params, c, pt.projector_px, &b)) {
        r->start_spread_px = std::max(r->start_spread_px, (a - b).norm());
      }
    }
  }
}

// ceres::Covariance of the n parameters of problem's one block, in the
// tangent space of the gauge (SubsetManifold); false when it fails.
bool CeresCovariance(ceres::Problem* problem, int n, Eigen::MatrixXd* m) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-20;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  const double* x = blocks.at(0);
  const std::vector<std::pair<const double*, const double*>> pairs = {{x, x}};
  if (!cov.Compute(pairs, problem)) return false;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm(n, n);
  cov.GetCovarianceBlock(x, x, rm.data());
  *m = rm;
  return m->allFinite();
}

// r->covariance and r->sigma (n model parameters; zero when not computed).
void FillCovariance(const LabFitOptions& o, int n, const std::vector<int>& free, const SolveOutcome& best,
                    ceres::Problem* problem, LabFitResult* r) {
  r->covariance = Eigen::MatrixXd::Zero(kLabFitParamCount, kLabFitParamCount);
  const bool jacobian_finite = r->identifiability.singular_values.size() > 0 && r->identifiability.singular_values.allFinite();
  if (!(o.compute_covariance && best.converged && jacobian_finite)) return;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  bool ok = false;
  if (o.model == LabModelKind::kThesis && o.ceres_covariance) {
    ok = CeresCovariance(problem, n, &m);
  } else {
    // The same (JᵀJ)⁻¹ over the free parameters from the SVD of the
    // column-normalised Jacobian (ceres's DENSE_SVD covariance crashes on
    // the extended model in the installed Ceres 2.1).
    ok = FreeCovariance(r->identifiability, free, &m);
  }
  if (ok) {
    const double scale = o.scale_covariance_by_residual && r->dof > 0 ? r->chi2 / r->dof : 1.0;
    r->covariance.topLeftCorner(n, n) = scale * m;
    r->covariance_ok = true;
    for (int i = 0; i < kLabFitParamCount; ++i) r->sigma[static_cast<size_t>(i)] = std::sqrt(std::max(0.0, r->covariance(i, i)));
  }
}

}  // namespace

const char* LabFitParamName(int i) {
  return i < kLabParamCount ? LabParamName(i) : LabExtParamName(i - kLabParamCount);
}
const char* LabFitParamUnit(int i) {
  return i < kLabParamCount ? LabParamUnit(i) : LabExtParamUnit(i - kLabParamCount);
}

LabFitParams CombineLabParams(const LabParams& lp, const LabExtParams& ext) {
  LabFitParams p{};
  std::copy(lp.begin(), lp.end(), p.begin());
  std::copy(ext.begin(), ext.end(), p.begin() + kLabParamCount);
  return p;
}

LabParams ThesisPart(const LabFitParams& p) {
  LabParams lp{};
  std::copy(p.begin(), p.begin() + kLabParamCount, lp.begin());
  return lp;
}

LabExtParams ExtPart(const LabFitParams& p) {
  LabExtParams e{};
  std::copy(p.begin() + kLabParamCount, p.end(), e.begin());
  return e;
}

int LabModelParamCount(LabModelKind kind) { return kind == LabModelKind::kThesis ? kLabParamCount : kLabFitParamCount; }
const char* LabModelKindName(LabModelKind kind) { return kind == LabModelKind::kThesis ? "thesis-14" : "extended-17"; }

void SetDefaultLabBounds(const LabModelConstants& c, LabFitOptions* o) {
  const LabFitParams& x = o->initial;
  auto set = [&](int i, double lo, double hi) {
    o->lower[static_cast<size_t>(i)] = lo;
    o->upper[static_cast<size_t>(i)] = hi;
  };
  set(kFP, 0.8, 1.25);
  set(kFS, 0.8, 1.25);
  for (int i : {kSPx, kSPy, kSPz}) set(i, x[static_cast<size_t>(i)] - 0.2, x[static_cast<size_t>(i)] + 0.2);
  for (int i : {kPhiS, kThetaS, kPsiS}) set(i, x[static_cast<size_t>(i)] - 15 * kRadPerDeg, x[static_cast<size_t>(i)] + 15 * kRadPerDeg);
  for (int i : {kPhiPl, kThetaPl}) set(i, x[static_cast<size_t>(i)] - 20 * kRadPerDeg, x[static_cast<size_t>(i)] + 20 * kRadPerDeg);
  set(kDPl, 0.7 * x[kDPl], 1.4 * x[kDPl]);
  set(kOAx, 0.0, c.sensor_width_px);
  set(kOAy, 0.0, c.sensor_height_px);
  set(kK, -0.5, 0.5);
  set(kFitK1P, -0.5, 0.5);
  set(kFitK2P, -0.5, 0.5);
  set(kFitKappaPl, -0.2, 0.2);
}

LabFitResult FitLabModel(const std::vector<LabPoint>& points, const LabModelConstants& c, const LabFitOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CheckInputs(points, c, o);
  const int n = LabModelParamCount(o.model);
  const std::vector<int> free = FreeParams(n, o.fixed);
  const std::vector<Eigen::Matrix2d> whiten = Whitening(points, o.centroid_sigma_px);

  // Coarse to fine and staged (CoarseToFine), from several starts.
  CoarseToFine stages;
  MakeCoarseToFine(points, whiten, o, free.size(), &stages);
  std::unique_ptr<ceres::Problem> problem;
  std::vector<SolveOutcome> starts;
  const SolveOutcome best = MultiStartFit(stages, c, o, free, &starts, &problem);

  LabFitResult r;
  r.model = o.model;
  r.params = best.params;
  r.converged = best.converged;
  r.message = best.message;
  r.iterations = best.iterations;
  r.points = static_cast<int>(points.size());
  r.free_params = static_cast<int>(free.size());
  r.dof = 2 * r.points - r.free_params;
  r.chi2 = 2.0 * best.cost;
  FillResidualStats(points, c, o, &r);
  FillStartAgreement(starts, best, points, c, o, &r);

  for (int i : free) {
    const auto k = static_cast<size_t>(i);
    const double tol = o.bound_tolerance * (o.upper[k] - o.lower[k]);
    if (r.params[k] - o.lower[k] <= tol || o.upper[k] - r.params[k] <= tol) r.on_bound.push_back(i);
  }

  // Identifiability over all the model's parameters (the gauge included).
  if (o.compute_covariance) {
    std::unique_ptr<ceres::CostFunction> cost(n == kLabParamCount ? MakeCost<kLabParamCount>(points, whiten, c)
                                                                  : MakeCost<kLabFitParamCount>(points, whiten, c));
    r.identifiability = Identify(cost.get(), r.params, n, 2 * r.points, FixedInModel(n, o.fixed));
  }
  FillCovariance(o, n, free, best, problem.get(), &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void RequireUsableFit(const LabFitResult& fit, const LabFitOptions& o) {
  if (!fit.converged) {
    throw InputError(o.source, "fit", "the lab-parameter fit did not converge (" + fit.message +
                                          "); give a closer coarse guess, more points, or more iterations",
                     std::to_string(fit.iterations) + " iterations", "convergence");
  }
  if (!fit.on_bound.empty()) {
    std::string names;
    for (int i : fit.on_bound) {
      names += (names.empty() ? "" : ", ") + std::string(LabFitParamName(i)) + " = " +
               FormatValue(fit.params[static_cast<size_t>(i)]);
    }
    throw InputError(o.source, "bounds", "the fit ended on a bound, so the rig is not what the bounds describe; widen "
                                         "them or correct the coarse guess",
                     names, "strictly inside the bounds");
  }
  if (o.compute_covariance && !fit.covariance_ok) {
    throw InputError(o.source, "covariance",
                     "the parameter covariance does not exist (a gauge direction is free); fix D_pl, F_P and F_S",
                     std::to_string(fit.identifiability.rank) + " identifiable of " +
                         std::to_string(fit.identifiability.params.size()),
                     "a full-rank gauge-fixed Jacobian");
  }
}

bool PredictSensorPx(LabModelKind kind, const LabFitParams& p, const LabModelConstants& c,
                     const Eigen::Vector2d& projector_px, Eigen::Vector2d* sensor_px) {
  const double* ext = kind == LabModelKind::kExtended ? p.data() + kLabParamCount : nullptr;
  return ForwardImagedSensorPx<double>(p.data(), c, projector_px.x(), projector_px.y(), sensor_px->data(), ext);
}

bool PredictProjectorPx(LabModelKind kind, const LabFitParams& p, const LabModelConstants& c,
                        const Eigen::Vector2d& sensor_px, Eigen::Vector2d* projector_px) {
  const double* ext = kind == LabModelKind::kExtended ? p.data() + kLabParamCount : nullptr;
  return InverseProjectorPx<double>(p.data(), c, sensor_px.data(), projector_px->data(), ext);
}

Eigen::Matrix<double, 2, kLabFitParamCount> PredictionJacobian(LabModelKind kind, const LabFitParams& p,
                                                               const LabModelConstants& c,
                                                               const Eigen::Vector2d& projector_px) {
  using J = ceres::Jet<double, kLabFitParamCount>;
  std::array<J, kLabFitParamCount> x;
  for (int i = 0; i < kLabFitParamCount; ++i) x[static_cast<size_t>(i)] = J(p[static_cast<size_t>(i)], i);
  J out[2];
  const J* ext = kind == LabModelKind::kExtended ? x.data() + kLabParamCount : nullptr;
  Eigen::Matrix<double, 2, kLabFitParamCount> jac;
  jac.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (!ForwardImagedSensorPx<J>(x.data(), c, J(projector_px.x()), J(projector_px.y()), out, ext)) return jac;
  jac.row(0) = out[0].v.transpose();
  jac.row(1) = out[1].v.transpose();
  return jac;
}

Eigen::Matrix2d PredictionCovariance(const LabFitResult& fit, const LabModelConstants& c,
                                     const Eigen::Vector2d& projector_px) {
  const auto j = PredictionJacobian(fit.model, fit.params, c, projector_px);
  return j * fit.covariance * j.transpose();
}

LabFitParams ProjectToGauge(LabModelKind kind, const LabFitParams& truth, const LabModelConstants& c,
                            const std::vector<int>& fixed, const LabFitParams& gauge_values) {
  std::vector<LabPoint> pts;
  for (int j = 0; j < 19; ++j) {
    for (int i = 0; i < 25; ++i) {
      LabPoint pt;
      pt.projector_px = Eigen::Vector2d(c.projector_width_px * (0.05 + 0.9 * i / 24.0),
                                        c.projector_height_px * (0.05 + 0.9 * j / 18.0));
      if (PredictSensorPx(kind, truth, c, pt.projector_px, &pt.sensor_px)) pts.push_back(pt);
    }
  }
  LabFitOptions o;
  o.model = kind;
  o.initial = truth;
  for (int i : fixed) o.initial[static_cast<size_t>(i)] = gauge_values[static_cast<size_t>(i)];
  o.fixed = fixed;
  o.lower.fill(-1e6);
  o.upper.fill(1e6);
  o.centroid_sigma_px = 1.0;
  o.compute_covariance = false;
  o.max_iterations = 500;
  o.source = "gauge projection";
  return FitLabModel(pts, c, o).params;
}

}  // namespace starsim::calib
