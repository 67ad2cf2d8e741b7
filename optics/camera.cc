#include "optics/camera.h"

#include <algorithm>
#include <cmath>

namespace starsim::optics {

CameraParams Camera::Resolve(CameraParams params) {
  if (std::isnan(params.principal_x_px)) params.principal_x_px = 0.5 * params.width_px;
  if (std::isnan(params.principal_y_px)) params.principal_y_px = 0.5 * params.height_px;
  if (std::isnan(params.distortion.center_x_px)) params.distortion.center_x_px = params.principal_x_px;
  if (std::isnan(params.distortion.center_y_px)) params.distortion.center_y_px = params.principal_y_px;
  return params;
}

Camera::Camera(const CameraParams& params)
    : params_(Resolve(params)),
      principal_px_(params_.principal_x_px, params_.principal_y_px),
      distortion_(params_.distortion, params_.focal_length_m / params_.pitch_m) {}

std::optional<Eigen::Vector2d> Camera::PixelFromSensorDirection(const Eigen::Vector3d& d_sensor) const {
  if (!(d_sensor.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d ideal_px = principal_px_ + focal_length_px() * d_sensor.head<2>() / d_sensor.z();
  return distortion_.DistortedFromIdeal(ideal_px);
}

Eigen::Vector3d Camera::SensorDirectionFromPixel(const Eigen::Vector2d& p_px) const {
  const Eigen::Vector2d ideal_px = distortion_.IdealFromDistorted(p_px);
  const Eigen::Vector2d n = (ideal_px - principal_px_) / focal_length_px();
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

bool Camera::InsideDetector(const Eigen::Vector2d& p_px, double margin_px) const {
  return p_px.x() >= -margin_px && p_px.y() >= -margin_px &&
         p_px.x() <= params_.width_px + margin_px && p_px.y() <= params_.height_px + margin_px;
}

Eigen::Vector2d Camera::FieldOfViewRad() const {
  const double f = focal_length_px();
  const double cx = principal_px_.x(), cy = principal_px_.y();
  return {std::atan(cx / f) + std::atan((params_.width_px - cx) / f),
          std::atan(cy / f) + std::atan((params_.height_px - cy) / f)};
}

double Camera::BoundingConeHalfAngleRad(double margin_px) const {
  double max_angle = 0.0;
  const double w = params_.width_px, h = params_.height_px, m = margin_px;
  // Corners and edge midpoints of the detector grown by the margin.
  for (double x : {-m, 0.5 * w, w + m}) {
    for (double y : {-m, 0.5 * h, h + m}) {
      const Eigen::Vector3d d = SensorDirectionFromPixel({x, y});
      max_angle = std::max(max_angle, std::acos(std::clamp(d.z(), -1.0, 1.0)));
    }
  }
  return max_angle;
}

}  // namespace starsim::optics
