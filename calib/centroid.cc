#include "calib/centroid.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "calib/detection.h"
#include "core/errors.h"

namespace starsim::calib {

std::string_view BayerModeName(BayerMode mode) {
  switch (mode) {
    case BayerMode::kPerChannel: return "per-channel";
    case BayerMode::kGreenOnly: return "green";
    case BayerMode::kBin2x2: return "bin2x2";
  }
  return "?";
}

std::optional<BayerMode> ParseBayerMode(std::string_view name) {
  for (BayerMode m : kBayerModes) {
    if (BayerModeName(m) == name) return m;
  }
  return std::nullopt;
}

std::string_view CentroidMethodName(CentroidMethod method) {
  switch (method) {
    case CentroidMethod::kThesisMoment: return "thesis";
    case CentroidMethod::kCog: return "cog";
    case CentroidMethod::kIwcog: return "iwcog";
    case CentroidMethod::kGaussLsq: return "lsq";
    case CentroidMethod::kGaussMl: return "ml";
  }
  return "?";
}

std::optional<CentroidMethod> ParseCentroidMethod(std::string_view name) {
  for (CentroidMethod m : kCentroidMethods) {
    if (CentroidMethodName(m) == name) return m;
  }
  return std::nullopt;
}

std::vector<std::string> BayerModeNames() {
  std::vector<std::string> names;
  for (BayerMode m : kBayerModes) names.emplace_back(BayerModeName(m));
  return names;
}

std::vector<std::string> CentroidMethodNames() {
  std::vector<std::string> names;
  for (CentroidMethod m : kCentroidMethods) names.emplace_back(CentroidMethodName(m));
  return names;
}

std::string CentroidMethodList() {
  std::string list;
  for (const std::string& n : CentroidMethodNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

namespace {

constexpr double kInvSqrt2Pi = 0.3989422804014327;

// Φ(b) − Φ(a) without cancellation in the tails.
double NormalInterval(double a, double b) {
  if (a > 0.0) return 0.5 * (std::erfc(a / M_SQRT2) - std::erfc(b / M_SQRT2));
  if (b < 0.0) return 0.5 * (std::erfc(-b / M_SQRT2) - std::erfc(-a / M_SQRT2));
  return 0.5 * (std::erf(b / M_SQRT2) - std::erf(a / M_SQRT2));
}

double NormalPdf(double u) { return kInvSqrt2Pi * std::exp(-0.5 * u * u); }

// Median and MAD-σ, then the mean of values within 3σ of the median.
double ClippedMean(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double median = v[mid];
  std::vector<double> dev(v.size());
  for (size_t i = 0; i < v.size(); ++i) dev[i] = std::fabs(v[i] - median);
  std::nth_element(dev.begin(), dev.begin() + mid, dev.end());
  const double sigma = std::max(1.4826 * dev[mid], 1e-6);
  double sum = 0;
  int n = 0;
  for (double x : v) {
    if (std::fabs(x - median) <= 3 * sigma) sum += x, ++n;
  }
  return n > 0 ? sum / n : median;
}

struct Moments {
  bool ok = false;
  double x = 0, y = 0, sum = 0, m2 = 0;
};

// Weighted first moment of background-subtracted, group-normalised values.
// weight_sigma <= 0 means no weight (plain CoG); subtract=false keeps the
// background (the thesis moment).
Moments FirstMoment(const Stamp& s, const std::array<double, 3>& norm, bool subtract, double cx, double cy,
                    double weight_sigma) {
  Moments m;
  double sx = 0, sy = 0, sw = 0, sr2 = 0;
  const double inv2s2 = weight_sigma > 0 ? 0.5 / (weight_sigma * weight_sigma) : 0.0;
  for (const StampPixel& p : s.pixels) {
    const double v = (p.signal_e - (subtract ? p.background_e : 0.0)) * norm[p.group];
    const double dx = p.cx() - cx, dy = p.cy() - cy;
    const double w = weight_sigma > 0 ? std::exp(-(dx * dx + dy * dy) * inv2s2) : 1.0;
    sx += w * v * p.cx();
    sy += w * v * p.cy();
    sw += w * v;
    sr2 += w * v * (dx * dx + dy * dy);
  }
  if (!(sw > 0)) return m;
  m.ok = true;
  m.x = sx / sw;
  m.y = sy / sw;
  m.sum = sw;
  m.m2 = sr2 / sw;
  return m;
}

// The pixel-integrated round Gaussian model μ_i = b_i + N_g F_i(x, y, σ) and
// its gradient, parameters [x, y, σ, N_0 .. N_{G−1}].
struct ModelValue {
  double mu = 0;
  double f = 0;
  double dx = 0, dy = 0, ds = 0;  // ∂μ/∂x, ∂μ/∂y, ∂μ/∂σ
};

// Φ, 1 − Φ and φ at the integer pixel edges of a stamp along one axis, for
// the current centre and width: the model is separable, so a stamp of n²
// pixels needs 2n + 2 error functions per evaluation instead of 4 n².
struct EdgeTable {
  int lo = 0;
  std::vector<double> u, cdf, sf, pdf;
  void Fill(int lo_edge, int hi_edge, double centre, double sigma) {
    lo = lo_edge;
    const size_t n = static_cast<size_t>(hi_edge - lo_edge + 1);
    u.resize(n), cdf.resize(n), sf.resize(n), pdf.resize(n);
    for (size_t k = 0; k < n; ++k) {
      u[k] = (lo_edge + static_cast<double>(k) - centre) / sigma;
      // One erfc per edge: the small tail exactly, the other as 1 − it
      // (Interval never subtracts two values near 1).
      if (u[k] > 0) {
        sf[k] = 0.5 * std::erfc(u[k] / M_SQRT2);
        cdf[k] = 1.0 - sf[k];
      } else {
        cdf[k] = 0.5 * std::erfc(-u[k] / M_SQRT2);
        sf[k] = 1.0 - cdf[k];
      }
      pdf[k] = NormalPdf(u[k]);
    }
  }
  // Φ(u_r) − Φ(u_l) without cancellation in either tail.
  double Interval(int l, int r) const { return u[l] > 0 ? sf[l] - sf[r] : cdf[r] - cdf[l]; }
};

// Pixel p's model value and gradient in (x, y, σ) from edge tables filled at
// q = (x, y, σ, N_group...), whose first edges are x_lo, y_lo.
ModelValue PixelModel(const EdgeTable& ex, const EdgeTable& ey, int x_lo, int y_lo, const StampPixel& p, const double* q) {
  const int xl = p.x0 - x_lo, xr = xl + p.size, yl = p.y0 - y_lo, yr = yl + p.size;
  const double ax = ex.Interval(xl, xr), ay = ey.Interval(yl, yr), s = q[2], n = q[3 + p.group];
  ModelValue m;
  m.f = ax * ay;
  m.mu = p.background_e + n * m.f;
  m.dx = -n * ay * (ex.pdf[xr] - ex.pdf[xl]) / s;
  m.dy = -n * ax * (ey.pdf[yr] - ey.pdf[yl]) / s;
  m.ds = -n * (ay * (ex.u[xr] * ex.pdf[xr] - ex.u[xl] * ex.pdf[xl]) + ax * (ey.u[yr] * ey.pdf[yr] - ey.u[yl] * ey.pdf[yl])) / s;
  return m;
}

// Whole-stamp cost with analytic Jacobian: LSQ residual μ − d (eq. 4.7), or
// the signed Poisson deviance of the shifted-Poisson data d + σ_r².
class StampCost final : public ceres::CostFunction {
 public:
  StampCost(const std::vector<const StampPixel*>& pixels, int groups, bool ml)
      : pixels_(pixels), np_(3 + groups), ml_(ml) {
    set_num_residuals(static_cast<int>(pixels_.size()));
    mutable_parameter_block_sizes()->push_back(np_);
    for (const StampPixel* p : pixels_) {
      x_lo_ = std::min(x_lo_, p->x0), x_hi_ = std::max(x_hi_, p->x0 + p->size);
      y_lo_ = std::min(y_lo_, p->y0), y_hi_ = std::max(y_hi_, p->y0 + p->size);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* q = parameters[0];
    const double s = q[2];
    if (!(s > 0)) return false;
    ex_.Fill(x_lo_, x_hi_, q[0], s);
    ey_.Fill(y_lo_, y_hi_, q[1], s);
    for (size_t i = 0; i < pixels_.size(); ++i) {
      const StampPixel& p = *pixels_[i];
      const ModelValue m = PixelModel(ex_, ey_, x_lo_, y_lo_, p, q);
      double r, dr_dmu;
      if (ml_) {
        const double mu = m.mu + p.read_var_e2;
        if (!(mu > 0)) return false;
        const double d = std::max(p.signal_e + p.read_var_e2, 0.0);
        const double dev = 2.0 * (mu - d - (d > 0 ? d * std::log(mu / d) : 0.0));
        r = std::copysign(std::sqrt(std::max(dev, 0.0)), mu - d);
        dr_dmu = std::fabs(r) > 1e-9 * std::sqrt(mu) ? (1.0 - d / mu) / r : 1.0 / std::sqrt(mu);
      } else {
        r = m.mu - p.signal_e;
        dr_dmu = 1.0;
      }
      residuals[i] = r;
      if (jacobians && jacobians[0]) {
        double* row = jacobians[0] + i * np_;
        for (int j = 0; j < np_; ++j) row[j] = 0.0;
        row[0] = dr_dmu * m.dx;
        row[1] = dr_dmu * m.dy;
        row[2] = dr_dmu * m.ds;
        row[3 + p.group] = dr_dmu * m.f;
      }
    }
    return true;
  }

 private:
  std::vector<const StampPixel*> pixels_;
  int np_;
  bool ml_;
  int x_lo_ = 1 << 30, x_hi_ = -(1 << 30), y_lo_ = 1 << 30, y_hi_ = -(1 << 30);
  mutable EdgeTable ex_, ey_;  // scratch; one cost per fit, fits are not shared between threads
};

CentroidEstimate Fail(const std::string& why) {
  CentroidEstimate e;
  e.ok = false;
  e.message = why;
  return e;
}

CentroidEstimate MomentEstimate(const Stamp& s, const CentroidOptions& o, CentroidMethod method,
                                 double tolerance_px = 1e-7) {
  const std::array<double, 3> unit{1, 1, 1};
  const bool thesis = method == CentroidMethod::kThesisMoment;
  const auto norm = thesis ? unit : GroupNormalisation(s);
  const double px = s.peak_x + 0.5, py = s.peak_y + 0.5;
  Moments m = FirstMoment(s, norm, !thesis, px, py, 0.0);
  if (!m.ok) return Fail("no positive signal in the window");
  int it = 0;
  if (method == CentroidMethod::kIwcog) {
    // On 2×2 super-pixels a weight as narrow as the PSF samples too coarsely
    // (0.22 px bias at σ = 1.15 px); 3 px brings it to 0.006 px.
    const double weight_sigma = s.mode == BayerMode::kBin2x2 ? std::max(o.psf_sigma_px, 3.0) : o.psf_sigma_px;
    for (it = 1; it <= o.max_iterations; ++it) {
      const Moments next = FirstMoment(s, norm, true, m.x, m.y, weight_sigma);
      if (!next.ok) return Fail("weighted signal not positive");
      const double step = std::hypot(next.x - m.x, next.y - m.y);
      m = next;
      if (step < tolerance_px) break;
    }
  }
  CentroidEstimate e;
  e.ok = true;
  e.x_px = m.x;
  e.y_px = m.y;
  e.flux_e = m.sum;
  e.sigma_px = std::sqrt(std::max(m.m2 / 2.0, 0.0));
  e.iterations = it;
  return e;
}

// The separable model on a stamp, with the shape/flux structure of its
// gradient exploited: ∇μ_i is non-zero in x, y, σ and the pixel's own group
// flux only, so the normal matrix needs 10 products per pixel, not 21–36.
// Parameters q = [x, y, σ, N_0 .. N_{G−1}].
class StampModel {
 public:
  static constexpr int kMaxParams = 6;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;

  StampModel(const std::vector<const StampPixel*>& pixels, int groups) : pixels_(pixels), np_(3 + groups) {
    for (const StampPixel* p : pixels_) {
      x_lo_ = std::min(x_lo_, p->x0), x_hi_ = std::max(x_hi_, p->x0 + p->size);
      y_lo_ = std::min(y_lo_, p->y0), y_hi_ = std::max(y_hi_, p->y0 + p->size);
    }
  }
  int params() const { return np_; }

  // Pixel i's model value and gradient at the tables last filled.
  ModelValue At(const StampPixel& p, const double* q) const { return PixelModel(ex_, ey_, x_lo_, y_lo_, p, q); }
  void Fill(const double* q) const {
    ex_.Fill(x_lo_, x_hi_, q[0], q[2]);
    ey_.Fill(y_lo_, y_hi_, q[1], q[2]);
  }

  // Cost, gradient and Gauss–Newton (LSQ) / Fisher (ML) matrix at q.
  // ML: cost = Σ μ' − d' − d' ln(μ'/d') (half the Poisson deviance of the
  // shifted data d' = d + σ_r², μ' = μ + σ_r²), gradient Σ (1 − d'/μ') ∇μ,
  // Fisher Σ ∇μ∇μᵀ/μ'. LSQ: cost = ½ Σ (μ − d)², gradient Σ (μ − d) ∇μ,
  // matrix Σ ∇μ∇μᵀ (eq. 4.7). Returns false where μ' ≤ 0 (ML).
  bool Evaluate(const double* q, bool ml, double* cost, Vec* grad, Mat* info) const {
    if (!(q[2] > 0)) return false;
    Fill(q);
    double c = 0;
    double ss[6] = {0, 0, 0, 0, 0, 0};  // shape block xx xy xs yy ys ss
    double g3[3] = {0, 0, 0}, gn[3] = {0, 0, 0}, sn[3][3] = {}, nn[3] = {0, 0, 0};
    for (const StampPixel* pp : pixels_) {
      const StampPixel& p = *pp;
      const ModelValue m = At(p, q);
      double r, w;
      if (ml) {
        const double mu = m.mu + p.read_var_e2;
        if (!(mu > 0)) return false;
        const double d = std::max(p.signal_e + p.read_var_e2, 0.0);
        c += mu - d - (d > 0 ? d * std::log(mu / d) : 0.0);
        w = 1.0 / mu;
        r = 1.0 - d * w;
      } else {
        r = m.mu - p.signal_e;
        c += 0.5 * r * r;
        w = 1.0;
      }
      const int g = p.group;
      g3[0] += r * m.dx, g3[1] += r * m.dy, g3[2] += r * m.ds, gn[g] += r * m.f;
      const double wx = w * m.dx, wy = w * m.dy, ws = w * m.ds, wf = w * m.f;
      ss[0] += wx * m.dx, ss[1] += wx * m.dy, ss[2] += wx * m.ds;
      ss[3] += wy * m.dy, ss[4] += wy * m.ds, ss[5] += ws * m.ds;
      sn[g][0] += wf * m.dx, sn[g][1] += wf * m.dy, sn[g][2] += wf * m.ds, nn[g] += wf * m.f;
    }
    *cost = c;
    if (grad) {
      grad->resize(np_);
      for (int j = 0; j < 3; ++j) (*grad)[j] = g3[j];
      for (int k = 0; k + 3 < np_; ++k) (*grad)[3 + k] = gn[k];
    }
    if (info) {
      Mat& a = *info;
      a.setZero(np_, np_);
      a(0, 0) = ss[0], a(0, 1) = a(1, 0) = ss[1], a(0, 2) = a(2, 0) = ss[2];
      a(1, 1) = ss[3], a(1, 2) = a(2, 1) = ss[4], a(2, 2) = ss[5];
      for (int k = 0; k + 3 < np_; ++k) {
        for (int j = 0; j < 3; ++j) a(j, 3 + k) = a(3 + k, j) = sn[k][j];
        a(3 + k, 3 + k) = nn[k];
      }
    }
    return true;
  }

  // Covariance of (x, y) at the estimate: ML the inverse Fisher matrix, LSQ
  // the sandwich A⁻¹ M A⁻¹ with A = Σ ∇μ∇μᵀ, M = Σ ∇μ∇μᵀ (μ + σ_r²).
  Eigen::Matrix2d Covariance(const double* q, bool ml, double* flux) const {
    Fill(q);
    Mat a = Mat::Zero(np_, np_), mm = Mat::Zero(np_, np_);
    std::array<int, 3> count{};
    for (const StampPixel* p : pixels_) {
      const ModelValue m = At(*p, q);
      Vec g = Vec::Zero(np_);
      g[0] = m.dx, g[1] = m.dy, g[2] = m.ds, g[3 + p->group] = m.f;
      const double var = std::max(m.mu + p->read_var_e2, 1e-9);
      const double s2 = ml ? var : 1.0;
      a.noalias() += g * g.transpose() / s2;
      if (!ml) mm.noalias() += g * g.transpose() * var;
      ++count[p->group];
    }
    *flux = 0;
    for (int k = 0; k + 3 < np_; ++k) *flux += q[3 + k] * count[k] / static_cast<double>(pixels_.size());
    const Mat ainv = a.inverse();
    const Mat cov = ml ? ainv : Mat(ainv * mm * ainv);
    return cov.topLeftCorner<2, 2>();
  }

  // Starting fluxes: each group's background-subtracted sum over its model fraction.
  void InitialFluxes(double* q) const {
    Fill(q);
    std::array<double, 3> sum{}, frac{};
    for (int k = 0; k + 3 < np_; ++k) q[3 + k] = 1.0;
    for (const StampPixel* p : pixels_) {
      sum[p->group] += p->signal_e - p->background_e;
      frac[p->group] += At(*p, q).f;
    }
    for (int k = 0; k + 3 < np_; ++k) q[3 + k] = std::max(frac[k] > 0 ? sum[k] / frac[k] : 0.0, 1.0);
  }

 private:
  const std::vector<const StampPixel*>& pixels_;
  int np_;
  int x_lo_ = 1 << 30, x_hi_ = -(1 << 30), y_lo_ = 1 << 30, y_hi_ = -(1 << 30);
  mutable EdgeTable ex_, ey_;
};

// Levenberg–Marquardt with Marquardt's diagonal scaling and Nielsen's
// damping update (the gain ratio ρ of actual to predicted decrease sets λ),
// bounds by an active set: a parameter on a bound whose gradient points
// outward is held there for the step. From the IWCoG start a bright star
// converges in 4–7 steps. It stops when a step moves x, y, σ by < 1e-7 px
// and the fluxes by < 1e-7 relative, when the cost falls by < 1e-13
// relative, or when no damped step lowers it: within ≈ 1e-6 px of the
// optimum, ≥ 1000× below the bound of any star with a useful centroid.
int SolveLm(const StampModel& model, bool ml, double* q, const double* lo, const double* hi, int max_iterations,
            bool* ok) {
  using Vec = StampModel::Vec;
  using Mat = StampModel::Mat;
  const int np = model.params();
  double cost = 0;
  Vec g, gn;
  Mat a, an;
  *ok = model.Evaluate(q, ml, &cost, &g, &a);
  if (!*ok) return 0;
  double lambda = 1e-4, nu = 2.0;
  std::array<double, StampModel::kMaxParams> trial{};
  int it = 0;
  while (it < max_iterations) {
    ++it;
    Mat m = a;
    Vec rhs = -g;
    for (int j = 0; j < np; ++j) {
      m(j, j) = m(j, j) > 0 ? m(j, j) * (1.0 + lambda) : 1e-12;
      const bool held = (q[j] <= lo[j] && g[j] > 0) || (q[j] >= hi[j] && g[j] < 0);
      if (held) {
        m.row(j).setZero(), m.col(j).setZero();
        m(j, j) = 1.0, rhs[j] = 0.0;
      }
    }
    const Vec step = m.llt().solve(rhs);
    Vec d(np);
    double moved = 0;
    for (int j = 0; j < np; ++j) {
      trial[j] = std::clamp(q[j] + (std::isfinite(step[j]) ? step[j] : 0.0), lo[j], hi[j]);
      d[j] = trial[j] - q[j];
      moved = std::max(moved, std::fabs(d[j]) / (j < 3 ? 1.0 : std::max(std::fabs(q[j]), 1.0)));
    }
    const double predicted = -(g.dot(d) + 0.5 * d.dot(a * d));
    double cn = 0;
    const bool valid = model.Evaluate(trial.data(), ml, &cn, &gn, &an);
    if (valid && cn <= cost) {
      const double rho = predicted > 0 ? (cost - cn) / predicted : 1.0;
      const bool small = moved < 1e-7 || cost - cn <= 1e-13 * std::max(cost, 1.0);
      std::copy(trial.begin(), trial.begin() + np, q);
      cost = cn, g = gn, a = an;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      lambda = std::max(lambda, 1e-15);
      nu = 2.0;
      if (small) break;
    } else {
      if (moved < 1e-12) break;  // no damped step lowers the cost: at the minimum
      lambda *= nu, nu *= 2.0;
      if (lambda > 1e12) break;
    }
  }
  return it;
}

CentroidEstimate CeresSolve(const std::vector<const StampPixel*>& use, const Stamp& s, const CentroidOptions& o,
                            bool ml, std::vector<double>& q, const double* lo, const double* hi, int* iterations) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.disable_all_safety_checks = true;  // one block, built here
  ceres::Problem problem(po);
  problem.AddResidualBlock(new StampCost(use, s.groups, ml), nullptr, q.data());
  for (int j = 0; j < static_cast<int>(q.size()); ++j) {
    if (std::isfinite(lo[j])) problem.SetParameterLowerBound(q.data(), j, lo[j]);
    if (std::isfinite(hi[j])) problem.SetParameterUpperBound(q.data(), j, hi[j]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 3 + groups unknowns: the fastest exact solver
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  *iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable()) return Fail("fit did not converge: " + summary.message);
  CentroidEstimate ok;
  ok.ok = true;
  return ok;
}

CentroidEstimate FitEstimate(const Stamp& s, const CentroidOptions& o, bool ml) {
  CentroidOptions start = o;
  start.method = CentroidMethod::kIwcog;
  // A start within 0.01 px is as good as a converged IWCoG: LM takes it from there.
  CentroidEstimate init = MomentEstimate(s, start, CentroidMethod::kIwcog, 1e-2);
  if (!init.ok) init = MomentEstimate(s, start, CentroidMethod::kCog);
  if (!init.ok) return Fail("fit has no starting point: " + init.message);
  thread_local std::vector<const StampPixel*> use;
  use.clear();
  for (const StampPixel& p : s.pixels) {
    if (!p.saturated) use.push_back(&p);
  }
  const int np = 3 + s.groups;
  if (static_cast<int>(use.size()) < np + 2) return Fail("too few unsaturated pixels for a fit");
  const StampModel model(use, s.groups);
  std::vector<double> q(np, 0.0);
  q[0] = std::clamp(init.x_px, s.peak_x - 1.0, s.peak_x + 2.0);
  q[1] = std::clamp(init.y_px, s.peak_y - 1.0, s.peak_y + 2.0);
  q[2] = o.psf_sigma_px;
  model.InitialFluxes(q.data());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, StampModel::kMaxParams> lo, hi;
  lo.fill(ml ? 0.0 : -kInf), hi.fill(kInf);
  lo[0] = s.peak_x - s.half_px, hi[0] = s.peak_x + s.half_px + 1.0;
  lo[1] = s.peak_y - s.half_px, hi[1] = s.peak_y + s.half_px + 1.0;
  lo[2] = 0.25, hi[2] = 2.0 * s.half_px + 2.0;
  int iterations = 0;
  if (o.solver == FitSolver::kCeres) {
    const CentroidEstimate r = CeresSolve(use, s, o, ml, q, lo.data(), hi.data(), &iterations);
    if (!r.ok) return r;
  } else {
    bool ok = false;
    iterations = SolveLm(model, ml, q.data(), lo.data(), hi.data(), o.max_iterations, &ok);
    if (!ok) return Fail("fit did not converge: model not positive at the start");
  }
  CentroidEstimate e;
  e.ok = true;
  e.x_px = q[0];
  e.y_px = q[1];
  e.sigma_px = q[2];
  e.cov_px2 = model.Covariance(q.data(), ml, &e.flux_e);
  e.iterations = iterations;
  if (!e.cov_px2.allFinite()) e.cov_px2.setConstant(std::numeric_limits<double>::quiet_NaN());
  return e;
}

}  // namespace

Stamp ExtractStamp(const detector::Frame& frame, int peak_x, int peak_y, const StampOptions& options) {
  CheckFrameShape(frame);
  if (peak_x < 0 || peak_y < 0 || peak_x >= frame.width() || peak_y >= frame.height()) {
    throw InputError("frame", "peak", "peak pixel outside the frame",
                     std::to_string(peak_x) + "," + std::to_string(peak_y),
                     "[0, " + std::to_string(frame.width()) + ") x [0, " + std::to_string(frame.height()) + ")");
  }
  const double gain = frame.meta.gain_dn_per_e, black = frame.meta.black_level_dn;
  const double saturation_dn = frame.SaturationDn();  // full-well clipping, below the ADC maximum
  const double read_var = options.noise.read_noise_e * options.noise.read_noise_e + 1.0 / (12.0 * gain * gain) +
                          std::max(options.noise.extra_var_e2, 0.0);
  const int h = std::max(options.half_px, 1);
  const int ring = h + std::max(options.annulus_px, 1);
  const bool mono = frame.meta.bayer == detector::BayerPattern::kMono;

  // Per-channel local background from the ring h < max(|dx|,|dy|) <= ring.
  std::array<std::vector<double>, 3> ring_e;
  for (int y = std::max(peak_y - ring, 0); y <= std::min(peak_y + ring, frame.height() - 1); ++y) {
    for (int x = std::max(peak_x - ring, 0); x <= std::min(peak_x + ring, frame.width() - 1); ++x) {
      if (std::max(std::abs(x - peak_x), std::abs(y - peak_y)) <= h) continue;
      ring_e[static_cast<int>(frame.ChannelOf(x, y))].push_back((frame.dn.at(x, y) - black) / gain);
    }
  }
  std::array<double, 3> bg{};
  for (int c = 0; c < 3; ++c) bg[c] = ClippedMean(ring_e[c]);
  if (mono) bg[0] = bg[2] = bg[1];

  // A hot pixel or cosmic-ray hit (far above its noise, more than 4× the
  // excess of each of its 8 neighbours and 6× that of its same-colour pixels
  // 2 px away: no PSF wider than a pixel does that) is left out of the stamp
  // (the test of calib/detection.h).
  auto excess = [&](int x, int y) {
    return (frame.dn.at(x, y) - black) / gain - bg[static_cast<int>(frame.ChannelOf(x, y))];
  };
  auto is_hot = [&](int x, int y) {
    if (x <= 0 || y <= 0 || x + 1 >= frame.width() || y + 1 >= frame.height()) return false;
    const double v = excess(x, y);
    const double sigma = std::sqrt(std::max(bg[static_cast<int>(frame.ChannelOf(x, y))], 0.0) + read_var);
    if (v <= 5.0 * sigma || frame.dn.at(x, y) >= saturation_dn) return false;  // a clipped core is not hot
    return IsSharpPixel(excess, x, y, frame.width(), frame.height(), v, 6.0);
  };
  Stamp s;
  s.mode = options.mode;
  s.peak_x = frame.meta.origin_x_px + peak_x;
  s.peak_y = frame.meta.origin_y_px + peak_y;
  s.half_px = h;
  auto pixel = [&](int x, int y) {
    StampPixel p;
    p.x0 = frame.meta.origin_x_px + x;
    p.y0 = frame.meta.origin_y_px + y;
    const uint16_t dn = frame.dn.at(x, y);
    p.signal_e = (dn - black) / gain;
    p.background_e = bg[static_cast<int>(frame.ChannelOf(x, y))];
    p.read_var_e2 = read_var;
    p.saturated = dn >= saturation_dn;
    return p;
  };
  if (options.mode == BayerMode::kBin2x2) {
    // Super-pixels on the even full-sensor grid, covering the window.
    auto even = [](int v) { return v - (((v % 2) + 2) % 2); };
    const int ox = frame.meta.origin_x_px, oy = frame.meta.origin_y_px;
    const int bx_lo = even(ox + peak_x - h) - ox, bx_hi = even(ox + peak_x + h) - ox;
    const int by_lo = even(oy + peak_y - h) - oy, by_hi = even(oy + peak_y + h) - oy;
    for (int y = by_lo; y <= by_hi; y += 2) {
      for (int x = bx_lo; x <= bx_hi; x += 2) {
        if (x < 0 || y < 0 || x + 1 >= frame.width() || y + 1 >= frame.height()) continue;
        if (is_hot(x, y) || is_hot(x + 1, y) || is_hot(x, y + 1) || is_hot(x + 1, y + 1)) {
          ++s.bad_px;
          continue;
        }
        StampPixel b = pixel(x, y);
        b.size = 2;
        for (int k = 1; k < 4; ++k) {
          const StampPixel q = pixel(x + (k & 1), y + (k >> 1));
          b.signal_e += q.signal_e;
          b.background_e += q.background_e;
          b.saturated = b.saturated || q.saturated;
        }
        b.read_var_e2 = 4 * read_var;
        s.saturated = s.saturated || b.saturated;
        s.pixels.push_back(b);
      }
    }
    s.groups = 1;
    return s;
  }
  // Compact flux groups: the channels present, in R, G, B order.
  std::array<int, 3> group_of{0, 0, 0};
  if (options.mode == BayerMode::kPerChannel && !mono) {
    s.groups = 3;
    s.group_channel = {0, 1, 2};
    group_of = {0, 1, 2};
  } else {
    s.groups = 1;
    s.group_channel = {1, 1, 1};
  }
  for (int y = std::max(peak_y - h, 0); y <= std::min(peak_y + h, frame.height() - 1); ++y) {
    for (int x = std::max(peak_x - h, 0); x <= std::min(peak_x + h, frame.width() - 1); ++x) {
      const detector::Channel c = frame.ChannelOf(x, y);
      if (options.mode == BayerMode::kGreenOnly && !mono && c != detector::Channel::kGreen) continue;
      if (is_hot(x, y)) {
        ++s.bad_px;
        continue;
      }
      StampPixel p = pixel(x, y);
      p.group = mono ? 0 : group_of[static_cast<int>(c)];
      s.saturated = s.saturated || p.saturated;
      s.pixels.push_back(p);
    }
  }
  return s;
}

std::array<double, 3> GroupNormalisation(const Stamp& s) {
  std::array<double, 3> sum{}, n{}, norm{1, 1, 1};
  double total = 0, count = 0;
  for (const StampPixel& p : s.pixels) {
    sum[p.group] += p.signal_e - p.background_e;
    n[p.group] += 1;
    total += p.signal_e - p.background_e;
    count += 1;
  }
  if (s.groups <= 1 || !(total > 0)) return norm;
  // Only a significant channel flux is a trustworthy scale: with a noisy
  // or negative sum (faint star) the channel keeps its raw scale, and the
  // factors are bounded to [1/4, 4].
  std::array<double, 3> var{};
  for (const StampPixel& p : s.pixels) var[p.group] += std::max(p.signal_e, 0.0) + p.read_var_e2;
  const double mean = total / count;
  for (int g = 0; g < s.groups; ++g) {
    if (n[g] > 0 && sum[g] > 5.0 * std::sqrt(var[g])) norm[g] = std::clamp(mean / (sum[g] / n[g]), 0.25, 4.0);
  }
  return norm;
}

CentroidEstimate EstimateCentroid(const Stamp& stamp, const CentroidOptions& options) {
  if (stamp.pixels.empty()) return Fail("empty stamp");
  if (!(options.psf_sigma_px > 0) || !std::isfinite(options.psf_sigma_px)) {
    throw InputError("centroid options", "psf_sigma_px", "must be positive", FormatValue(options.psf_sigma_px),
                     "(0, 20]");
  }
  switch (options.method) {
    case CentroidMethod::kThesisMoment:
    case CentroidMethod::kCog:
    case CentroidMethod::kIwcog: return MomentEstimate(stamp, options, options.method);
    case CentroidMethod::kGaussLsq: return FitEstimate(stamp, options, false);
    case CentroidMethod::kGaussMl: return FitEstimate(stamp, options, true);
  }
  return Fail("unknown method");
}

double GaussianPixelFraction(double x_px, double y_px, double sigma_px, double x0, double x1, double y0,
                             double y1) {
  return NormalInterval((x0 - x_px) / sigma_px, (x1 - x_px) / sigma_px) *
         NormalInterval((y0 - y_px) / sigma_px, (y1 - y_px) / sigma_px);
}

double AnalyticMomentBiasPx(double phase_px, double sigma_px, int half_px, double phase_y_px,
                            double pedestal_ratio) {
  // Window pixels k = −h..h, pixel k spans [k − ½, k + ½], star at phase.
  double num = 0, den = 0, rows = 0;
  for (int k = -half_px; k <= half_px; ++k) {
    const double p = NormalInterval((k - 0.5 - phase_px) / sigma_px, (k + 0.5 - phase_px) / sigma_px);
    num += k * p;
    den += p;
    rows += NormalInterval((k - 0.5 - phase_y_px) / sigma_px, (k + 0.5 - phase_y_px) / sigma_px);
  }
  const double w = 2.0 * half_px + 1.0;
  // x-moment = N Σk p_k Σq / (N Σp Σq + W² B); the pedestal's own moment is 0.
  return num * rows / (den * rows + w * w * pedestal_ratio) - phase_px;
}

double AnalyticMomentBiasInfinitePx(double phase_px, double sigma_px) {
  double b = 0;
  for (int k = 1; k <= 20; ++k) {
    const double term = std::exp(-2.0 * M_PI * M_PI * sigma_px * sigma_px * k * k);
    if (term < 1e-18) break;
    b += ((k % 2) ? -1.0 : 1.0) / (M_PI * k) * term * std::sin(2.0 * M_PI * k * phase_px);
  }
  return b;
}

}  // namespace starsim::calib
