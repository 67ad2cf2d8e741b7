#include "optics/distortion.h"

#include <cmath>

#include <Eigen/Dense>

#include "core/errors.h"

namespace starsim::optics {

Distortion::Distortion(const DistortionParams& params, double focal_length_px)
    : params_(params), center_px_(params.center_x_px, params.center_y_px),
      focal_length_px_(focal_length_px) {
  STARSIM_CHECK(std::isfinite(center_px_.x()) && std::isfinite(center_px_.y()));
  STARSIM_CHECK(focal_length_px > 0.0);
}

Eigen::Vector2d Distortion::IdealFromDistorted(const Eigen::Vector2d& distorted_px) const {
  switch (params_.model) {
    case DistortionModel::kNone:
      return distorted_px;
    case DistortionModel::kThesisRadial: {
      const Eigen::Vector2d s_opt_prime = distorted_px - center_px_;          // eq. 2.21
      const double r2 = (s_opt_prime / focal_length_px_).squaredNorm();       // eq. 2.24
      const Eigen::Vector2d delta = s_opt_prime * params_.k * (r2 + r2 * r2);  // eq. 2.23
      return s_opt_prime + delta + center_px_;                                // eqs. 2.22, 2.25
    }
    case DistortionModel::kBrownConrady: {
      // Newton on F(x) = forward(x) − x_d, starting from x_d.
      const Eigen::Vector2d target = (distorted_px - center_px_) / focal_length_px_;
      Eigen::Vector2d x = target;
      for (int iter = 0; iter < 50; ++iter) {
        const Eigen::Vector2d f = BrownConradyForward(x) - target;
        if (f.norm() < 1e-16) break;
        constexpr double kStep = 1e-7;
        Eigen::Matrix2d jac;
        for (int c = 0; c < 2; ++c) {
          Eigen::Vector2d dx = Eigen::Vector2d::Zero();
          dx[c] = kStep;
          jac.col(c) = (BrownConradyForward(x + dx) - BrownConradyForward(x - dx)) / (2 * kStep);
        }
        x -= jac.partialPivLu().solve(f);
      }
      return x * focal_length_px_ + center_px_;
    }
  }
  return distorted_px;
}

Eigen::Vector2d Distortion::DistortedFromIdeal(const Eigen::Vector2d& ideal_px) const {
  switch (params_.model) {
    case DistortionModel::kNone:
      return ideal_px;
    case DistortionModel::kThesisRadial: {
      // Solve r_d (1 + K (r_d² + r_d⁴)) = r_u for r_d by Newton (eq. 2.23 inverted).
      const Eigen::Vector2d u = (ideal_px - center_px_) / focal_length_px_;
      const double r_u = u.norm();
      if (r_u == 0.0) return ideal_px;
      const double k = params_.k;
      double r = r_u;
      for (int iter = 0; iter < 50; ++iter) {
        const double r2 = r * r;
        const double g = r * (1.0 + k * (r2 + r2 * r2)) - r_u;
        const double dg = 1.0 + k * (3.0 * r2 + 5.0 * r2 * r2);
        const double step = g / dg;
        r -= step;
        if (std::fabs(step) < 1e-17) break;
      }
      return center_px_ + (ideal_px - center_px_) * (r / r_u);
    }
    case DistortionModel::kBrownConrady:
      return BrownConradyForward((ideal_px - center_px_) / focal_length_px_) * focal_length_px_ +
             center_px_;
  }
  return ideal_px;
}

Eigen::Vector2d Distortion::BrownConradyForward(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (params_.k1 + r2 * (params_.k2 + r2 * params_.k3));
  return {x * radial + 2.0 * params_.p1 * x * y + params_.p2 * (r2 + 2.0 * x * x),
          y * radial + params_.p1 * (r2 + 2.0 * y * y) + 2.0 * params_.p2 * x * y};
}

}  // namespace starsim::optics
