#include "calib/psf_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace starsim::calib {
namespace {

constexpr int kMaxParams = 8;  // x, y, 3 fluxes, 3 backgrounds
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;

// Parameter layout: x, y, N_0 … N_{G−1}, then b_0 … b_{G−1} when fitted.
struct Layout {
  int groups = 1;
  bool background = true;
  int size() const { return 2 + groups * (background ? 2 : 1); }
};

int ChannelOf(const Stamp& s, const StampPixel& p) { return s.group_channel[p.group]; }

// μ_i and ∇μ_i at q for every pixel, with the Poisson cost, score and Fisher
// matrix of the shifted data. Returns false where some μ + σ_r² ≤ 0.
bool Evaluate(const Stamp& s, const optics::SampledEpsf& psf, const Layout& l, const Vec& q, double* cost, Vec* score,
              Mat* fisher) {
  const int np = l.size();
  double c = 0;
  if (score) score->setZero(np);
  if (fisher) fisher->setZero(np, np);
  Vec g(np);
  for (const StampPixel& p : s.pixels) {
    if (p.saturated) continue;
    double ex, ey;
    const double e = psf.Value(ChannelOf(s, p), p.cx() - q[0], p.cy() - q[1], &ex, &ey);
    const double n = q[2 + p.group];
    const double b = l.background ? q[2 + l.groups + p.group] : p.background_e;
    const double mu = n * e + b + p.read_var_e2;
    if (!(mu > 0)) return false;
    const double d = std::max(p.signal_e + p.read_var_e2, 0.0);
    c += mu - d - (d > 0 ? d * std::log(mu / d) : 0.0);
    g.setZero();
    g[0] = -n * ex, g[1] = -n * ey, g[2 + p.group] = e;
    if (l.background) g[2 + l.groups + p.group] = 1.0;
    if (score) *score += (d / mu - 1.0) * g;
    if (fisher) fisher->noalias() += g * g.transpose() / mu;
  }
  *cost = c;
  return true;
}

PsfFitResult Fail(const std::string& why) {
  PsfFitResult r;
  r.message = why;
  return r;
}

}  // namespace

optics::SampledEpsf SampleEpsf(const optics::Psf& psf, double x_px, double y_px, double b_v, int samples_per_px,
                               int half_px) {
  const int s = samples_per_px, h = half_px * s + 2 + s, n = 2 * h + 1;
  optics::SampledEpsf e;
  e.samples_per_px = s;
  e.half_samples = h;
  const double x0 = std::floor(x_px), y0 = std::floor(y_px);
  for (int c = 0; c < 3; ++c) {
    std::vector<float> grid(static_cast<size_t>(n) * n, 0.0f);
    for (int pv = 0; pv < s; ++pv) {
      for (int pu = 0; pu < s; ++pu) {
        // Pixel X's centre then sits at offset (X − x0) + pu/s from the star.
        const optics::PsfStamp st = psf.RenderStar(x0 + 0.5 - static_cast<double>(pu) / s,
                                                   y0 + 0.5 - static_cast<double>(pv) / s, c, b_v);
        for (int j = 0; j < st.height; ++j) {
          for (int i = 0; i < st.width; ++i) {
            const int gi = (st.x0 + i - static_cast<int>(x0)) * s + pu + h;
            const int gj = (st.y0 + j - static_cast<int>(y0)) * s + pv + h;
            if (gi < 0 || gj < 0 || gi >= n || gj >= n) continue;
            grid[static_cast<size_t>(gj) * n + gi] = static_cast<float>(st.fraction[static_cast<size_t>(j) * st.width + i]);
          }
        }
      }
    }
    optics::PrefilterCubicBSpline(n, &grid);
    e.coeff[c] = std::move(grid);
  }
  return e;
}

PsfFitResult FitPsf(const Stamp& stamp, const optics::SampledEpsf& psf, double x0_px, double y0_px,
                    const PsfFitOptions& options) {
  if (stamp.mode == BayerMode::kBin2x2) return Fail("PSF fit needs unbinned pixels (per-channel or green)");
  Layout l{stamp.groups, options.fit_background};
  const int np = l.size();
  int used = 0;
  std::array<double, 3> sum{}, frac{}, bg{}, count{};
  for (const StampPixel& p : stamp.pixels) {
    if (p.saturated) continue;
    ++used;
    double ex, ey;
    sum[p.group] += p.signal_e - p.background_e;
    frac[p.group] += psf.Value(ChannelOf(stamp, p), p.cx() - x0_px, p.cy() - y0_px, &ex, &ey);
    bg[p.group] += p.background_e, ++count[p.group];
  }
  if (used < np + 2) return Fail("too few unsaturated pixels for a PSF fit");
  Vec q(np);
  q[0] = x0_px, q[1] = y0_px;
  for (int g = 0; g < l.groups; ++g) {
    q[2 + g] = std::max(frac[g] > 0 ? sum[g] / frac[g] : 0.0, 1.0);
    if (l.background) q[2 + l.groups + g] = count[g] > 0 ? bg[g] / count[g] : 0.0;
  }
  double cost;
  Vec score;
  Mat fisher;
  if (!Evaluate(stamp, psf, l, q, &cost, &score, &fisher)) return Fail("PSF model not positive at the start");
  double lambda = 1e-3;
  PsfFitResult r;
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    Mat a = fisher;
    for (int j = 0; j < np; ++j) a(j, j) *= 1.0 + lambda;
    const Vec step = a.llt().solve(score);
    if (!step.allFinite()) return Fail("PSF fit: singular Fisher matrix");
    Vec trial = q + step;
    for (int g = 0; g < l.groups; ++g) trial[2 + g] = std::max(trial[2 + g], 1e-3);
    double c2;
    Vec s2;
    Mat f2;
    if (Evaluate(stamp, psf, l, trial, &c2, &s2, &f2) && c2 <= cost + 1e-12 * std::fabs(cost)) {
      const bool small = std::fabs(step[0]) < 1e-6 && std::fabs(step[1]) < 1e-6;
      q = trial, cost = c2, score = s2, fisher = f2;
      lambda = std::max(lambda / 10, 1e-9);
      if (small) break;
    } else {
      lambda *= 10;
      if (lambda > 1e8) break;  // no damped step lowers the cost: at the minimum
    }
  }
  const Mat cov = fisher.inverse();
  r.ok = cov.allFinite();
  if (!r.ok) r.message = "PSF fit: singular Fisher matrix at the estimate";
  r.x_px = q[0], r.y_px = q[1];
  r.cov_px2 = cov.topLeftCorner<2, 2>();
  for (int g = 0; g < l.groups; ++g) {
    r.flux_e[g] = q[2 + g];
    r.background_e[g] = l.background ? q[2 + l.groups + g] : 0.0;
  }
  r.deviance = 2 * cost;
  return r;
}

Eigen::Matrix2d PsfFitCramerRao(const Stamp& geometry, const optics::SampledEpsf& psf, const PsfTruth& truth,
                                bool fit_background) {
  Layout l{geometry.groups, fit_background};
  Vec q(l.size());
  q[0] = truth.x_px, q[1] = truth.y_px;
  for (int g = 0; g < l.groups; ++g) {
    q[2 + g] = truth.flux_e[g];
    if (fit_background) q[2 + l.groups + g] = truth.background_e[g];
  }
  // The Fisher matrix depends on the data only through μ: evaluate it on a
  // copy whose "signal" is the mean (its cost and score are then unused).
  Stamp mean = geometry;
  for (StampPixel& p : mean.pixels) {
    double ex, ey;
    p.signal_e = truth.flux_e[p.group] * psf.Value(ChannelOf(mean, p), p.cx() - truth.x_px, p.cy() - truth.y_px, &ex, &ey) +
                 truth.background_e[p.group];
    if (!fit_background) p.background_e = truth.background_e[p.group];
  }
  double cost;
  Mat fisher;
  if (!Evaluate(mean, psf, l, q, &cost, nullptr, &fisher)) return Eigen::Matrix2d::Constant(std::nan(""));
  return Mat(fisher.inverse()).topLeftCorner<2, 2>();
}

}  // namespace starsim::calib
