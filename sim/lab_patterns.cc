#include "sim/lab_patterns.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace starsim::sim {
namespace {

// 6-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr double kGlX[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                            0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
constexpr double kGlW[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                            0.4679139345726910, 0.3607615730481386, 0.1713244923791704};

double Pdf(const BvnSpot& s, double x, double y) {  // eq. 2.30–2.31
  const double dx = (x - s.centre_px.x()) / s.sigma_px, dy = (y - s.centre_px.y()) / s.sigma_px;
  const double one_m = 1.0 - s.rho * s.rho;
  const double z = dy * dy - 2.0 * s.rho * dy * dx + dx * dx;
  return std::exp(-z / (2.0 * one_m)) / (2.0 * M_PI * s.sigma_px * s.sigma_px * std::sqrt(one_m));
}

void Check(const BvnSpot& s) {
  if (!(s.sigma_px > 0.0) || !std::isfinite(s.sigma_px)) throw std::invalid_argument("BVN spot: sigma_px must be > 0");
  if (!(std::fabs(s.rho) < 1.0)) throw std::invalid_argument("BVN spot: |rho| must be < 1");
  if (!s.centre_px.allFinite() || !std::isfinite(s.amplitude)) throw std::invalid_argument("BVN spot: non-finite centre or amplitude");
}

}  // namespace

double BvnPixelIntegral(const BvnSpot& s, double x0, double x1, double y0, double y1) {
  if (s.rho == 0.0) {
    const double k = 1.0 / (std::sqrt(2.0) * s.sigma_px);
    const double ix = 0.5 * (std::erf((x1 - s.centre_px.x()) * k) - std::erf((x0 - s.centre_px.x()) * k));
    const double iy = 0.5 * (std::erf((y1 - s.centre_px.y()) * k) - std::erf((y0 - s.centre_px.y()) * k));
    return ix * iy;
  }
  const double hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0), mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) sum += kGlW[i] * kGlW[j] * Pdf(s, mx + hx * kGlX[i], my + hy * kGlX[j]);
  }
  return sum * hx * hy;
}

Image<float> DrawBvnSpots(int width, int height, const std::vector<BvnSpot>& spots, const SpotOptions& o) {
  Image<double> light(width, height, 0.0);
  for (const auto& s : spots) {
    Check(s);
    const double norm = s.amplitude * 2.0 * M_PI * s.sigma_px * s.sigma_px * std::sqrt(1.0 - s.rho * s.rho);
    const double reach = 6.0 * s.sigma_px / std::sqrt(1.0 - std::fabs(s.rho)) + 1.0;
    const int x0 = std::max(0, static_cast<int>(std::floor(s.centre_px.x() - reach)));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(s.centre_px.x() + reach)));
    const int y0 = std::max(0, static_cast<int>(std::floor(s.centre_px.y() - reach)));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(s.centre_px.y() + reach)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) light.at(x, y) += norm * BvnPixelIntegral(s, x, x + 1.0, y, y + 1.0);
    }
  }
  Image<float> out(width, height);
  for (int64_t i = 0; i < out.size(); ++i) {
    const double l = std::clamp(light.data[i] + o.background, 0.0, 1.0);
    out.data[i] = static_cast<float>(o.linearize ? std::pow(l, 1.0 / o.gamma) : l);
  }
  return out;
}

std::vector<Eigen::Vector2d> GridPoints(int width, int height, int columns, int rows, double span) {
  if (columns < 1 || rows < 1 || !(span > 0.0 && span <= 1.0)) throw std::invalid_argument("GridPoints: bad grid");
  std::vector<Eigen::Vector2d> out;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const double fx = columns == 1 ? 0.5 : 0.5 * (1.0 - span) + span * i / (columns - 1.0);
      const double fy = rows == 1 ? 0.5 : 0.5 * (1.0 - span) + span * j / (rows - 1.0);
      out.emplace_back(fx * width, fy * height);
    }
  }
  return out;
}

std::array<Eigen::Vector2d, 3> MockTriangle(const Eigen::Vector2d& centre, double radius, int step, int steps) {
  const double rotation = 2.0 * M_PI * step / steps;
  std::array<Eigen::Vector2d, 3> out;
  for (int j = 0; j < 3; ++j) {
    const double a = rotation + 2.0 * M_PI * j / 3.0;
    out[j] = centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return out;
}

}  // namespace starsim::sim
