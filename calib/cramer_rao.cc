#include "calib/cramer_rao.h"

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "core/errors.h"

namespace starsim::calib {

namespace {

void CheckNonNegative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0) throw InputError("Cramér–Rao request", key, "must be finite and >= 0", FormatValue(v), "[0, inf)");
}

// Stamps of every channel on one common grid (the union of their extents).
struct Grid {
  int x0 = 0, y0 = 0, w = 0, h = 0;
};

std::vector<double> OnGrid(const optics::PsfStamp& s, const Grid& g) {
  std::vector<double> out(static_cast<size_t>(g.w) * g.h, 0.0);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const int gx = s.x0 + x - g.x0, gy = s.y0 + y - g.y0;
      if (gx < 0 || gy < 0 || gx >= g.w || gy >= g.h) continue;
      out[static_cast<size_t>(gy) * g.w + gx] = s.fraction[static_cast<size_t>(y) * s.width + x];
    }
  }
  return out;
}

}  // namespace

CrbResult CentroidCramerRao(const optics::Psf& psf, const CrbRequest& r) {
  if (!std::isfinite(r.x_px) || !std::isfinite(r.y_px)) {
    throw InputError("Cramér–Rao request", "x_px/y_px", "must be finite", FormatValue(r.x_px) + "," + FormatValue(r.y_px), "finite");
  }
  for (int c = 0; c < 3; ++c) CheckNonNegative("star_e", r.star_e[c]), CheckNonNegative("background_e", r.background_e[c]);
  CheckNonNegative("read_noise_e", r.read_noise_e);
  CheckNonNegative("fixed_pattern_var_e2", r.fixed_pattern_var_e2);
  CheckNonNegative("prnu_fraction", r.prnu_fraction);
  const double quant = r.gain_dn_per_e > 0 ? 1.0 / (12.0 * r.gain_dn_per_e * r.gain_dn_per_e) : 0.0;
  const double read_var = r.read_noise_e * r.read_noise_e + quant;

  // Central differences in x and y on the pixel-integrated PSF of each channel.
  constexpr double kStep = 1e-3;
  const double radius = psf.SupportRadiusPx() + 2.0;
  Grid g;
  g.x0 = static_cast<int>(std::floor(r.x_px - radius));
  g.y0 = static_cast<int>(std::floor(r.y_px - radius));
  g.w = g.h = static_cast<int>(2 * radius + 2);
  std::array<std::vector<double>, 3> f, fx, fy;
  for (int c = 0; c < 3; ++c) {
    if (r.star_e[c] <= 0) continue;
    f[c] = OnGrid(psf.Render(r.x_px, r.y_px, c), g);
    const auto xp = OnGrid(psf.Render(r.x_px + kStep, r.y_px, c), g), xm = OnGrid(psf.Render(r.x_px - kStep, r.y_px, c), g);
    const auto yp = OnGrid(psf.Render(r.x_px, r.y_px + kStep, c), g), ym = OnGrid(psf.Render(r.x_px, r.y_px - kStep, c), g);
    fx[c].resize(f[c].size());
    fy[c].resize(f[c].size());
    for (size_t i = 0; i < f[c].size(); ++i) {
      fx[c][i] = (xp[i] - xm[i]) / (2 * kStep);
      fy[c][i] = (yp[i] - ym[i]) / (2 * kStep);
    }
  }
  // Parameter layout: x, y, then one flux per channel with light.
  std::array<int, 3> index{-1, -1, -1};
  int np = 2;
  if (!r.flux_known) {
    for (int c = 0; c < 3; ++c) {
      if (r.star_e[c] > 0) index[c] = np++;
    }
  }
  Eigen::MatrixXd fisher = Eigen::MatrixXd::Zero(np, np);
  double snr2 = 0;
  for (int y = 0; y < g.h; ++y) {
    for (int x = 0; x < g.w; ++x) {
      const int c = static_cast<int>(detector::ChannelAt(r.bayer, g.x0 + x, g.y0 + y));
      if (r.star_e[c] <= 0) continue;
      const size_t i = static_cast<size_t>(y) * g.w + x;
      const double signal = r.star_e[c] * f[c][i];
      const double var = signal + r.background_e[c] + read_var + r.fixed_pattern_var_e2 +
                         (r.prnu_fraction * signal) * (r.prnu_fraction * signal);
      if (!(var > 0)) continue;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(np);
      d[0] = r.star_e[c] * fx[c][i];
      d[1] = r.star_e[c] * fy[c][i];
      if (index[c] >= 0) d[index[c]] = f[c][i];
      fisher += d * d.transpose() / var;
      snr2 += signal * signal / var;
    }
  }
  CrbResult out;
  out.snr = std::sqrt(snr2);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(fisher);
  if (!lu.isInvertible()) {
    out.cov_px2.setConstant(std::numeric_limits<double>::infinity());
    out.sigma_x_px = out.sigma_y_px = std::numeric_limits<double>::infinity();
    return out;
  }
  const Eigen::MatrixXd inv = lu.inverse();
  out.cov_px2 = inv.topLeftCorner<2, 2>();
  out.sigma_x_px = std::sqrt(out.cov_px2(0, 0));
  out.sigma_y_px = std::sqrt(out.cov_px2(1, 1));
  return out;
}

}  // namespace starsim::calib
