// The sensor camera: pinhole projection with distortion (optics/camera.h).
//
// Sensor frame (docs/conventions.md): +z along the boresight (out of the lens
// towards the scene), +x along detector columns (right in the image), +y along
// detector rows (down in the image). A direction d_sensor with d.z > 0 lands
// at the ideal pinhole position
//     x_ideal = c_x + f_px d.x / d.z,   y_ideal = c_y + f_px d.y / d.z
// (f_px = focal length / pixel pitch, (c_x, c_y) the principal point in
// continuous image coordinates, pixel (i, j) centred at (i + 0.5, j + 0.5)),
// and the distortion then moves it (optics/distortion.h).
//
// Defaults are the thesis prototype (Dzamba 2009, section 1.2): 2592 x 1944
// pixels of 2.2 µm, f = 12 mm, 6 mm aperture (F/2.0), FOV ≈ 26.7° x 20.2°.
#pragma once

#include <cmath>

#include <limits>
#include <optional>

#include <Eigen/Core>

#include "optics/distortion.h"

namespace starsim::optics {

struct CameraParams {
  int width_px = 2592;
  int height_px = 1944;
  double pitch_m = 2.2e-6;             // square pixels
  double focal_length_m = 12e-3;
  double aperture_diameter_m = 6e-3;   // entrance pupil
  double optics_transmission = 0.85;   // lens + window, flat in wavelength (assumed)
  // Principal point in continuous image coordinates; NaN = the detector
  // centre (width/2, height/2).
  double principal_x_px = std::numeric_limits<double>::quiet_NaN();
  double principal_y_px = std::numeric_limits<double>::quiet_NaN();
  DistortionParams distortion;
};

class Camera {
 public:
  explicit Camera(const CameraParams& params);

  // Where a ray arriving from direction d_sensor (any length) lands, in
  // pixels. nullopt when the direction is not in front of the lens
  // (d.z <= 0). The result may lie outside the detector.
  std::optional<Eigen::Vector2d> PixelFromSensorDirection(const Eigen::Vector3d& d_sensor) const;

  // Unit direction of the ray that lands at pixel position p_px.
  Eigen::Vector3d SensorDirectionFromPixel(const Eigen::Vector2d& p_px) const;

  bool InsideDetector(const Eigen::Vector2d& p_px, double margin_px = 0.0) const;

  const CameraParams& params() const { return params_; }
  const Distortion& distortion() const { return distortion_; }
  double focal_length_px() const { return params_.focal_length_m / params_.pitch_m; }
  double f_number() const { return params_.focal_length_m / params_.aperture_diameter_m; }
  // Area of the entrance pupil (unobscured), m².
  double pupil_area_m2() const {
    const double r = 0.5 * params_.aperture_diameter_m;
    return M_PI * r * r;
  }
  Eigen::Vector2d principal_point_px() const { return principal_px_; }
  // Full field of view along x and y through the principal point, radians.
  Eigen::Vector2d FieldOfViewRad() const;
  // Half-angle of the cone that contains the whole detector (with a margin).
  double BoundingConeHalfAngleRad(double margin_px) const;

 private:
  static CameraParams Resolve(CameraParams params);

  CameraParams params_;
  Eigen::Vector2d principal_px_;
  Distortion distortion_;
};

}  // namespace starsim::optics
