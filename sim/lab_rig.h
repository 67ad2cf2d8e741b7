// The projector–screen–sensor lab as a ray-traced geometry (sim/lab_rig.h):
// Dzamba (2009) sections 2.1.2–2.2, Figs 2.1–2.4, built with Embree 3.
//
// Frames (docs/lab.md): the projector frame P is the world frame: origin at
// the projector's pinhole, +z along its boresight towards the screen, +x
// along LCD columns, +y along LCD rows. The screen is a plane through
// (0, 0, D_pl) with normal n = R1(Φ_pl) R2(Θ_pl) ẑ (eq. 2.5–2.6; R1, R2, R3 the
// active elementary rotations, calib/lab_model.h), optionally curved or
// wavy (a triangle mesh). The sensor's lens centre (pinhole, entrance pupil)
// is at S_P with R_projector_from_sensor = R1(Φ_s) R2(Θ_s) R3(Ψ_s)
// (eq. 2.11–2.13); its image geometry is optics::Camera (pinhole about the
// principal point, then the distortion) with the camera's focal length as
// the principal distance (lens to detector), and a thin lens of the
// camera's aperture focused at focus_distance_m for defocus.
//
// The analytic model of calib/lab_model.h describes exactly this rig when
// the projector has no distortion, the screen is flat and the sensor
// distortion is kThesisRadial or none, with F_P = focal / nominal focal etc.
// (scenarios/lab_scenario.h: LabParamsFromRig).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optics/camera.h"
#include "optics/distortion.h"

namespace starsim::sim {

struct ProjectorParams {
  int width_px = 1024;  // section 2.1.3: NEC LT245, 1024 x 768, 6.45 µm, f = 22.1 mm
  int height_px = 768;
  double pitch_m = 6.45e-6;
  double focal_length_m = 22.1e-3;          // the true focal length
  double nominal_focal_length_m = 22.1e-3;  // what the model assumes (F_P = true / nominal)
  // Open (light-passing) fraction of each LCD pixel, a centred square of
  // side sqrt(fill) pitch; the rest is the inter-pixel gap (screen door).
  double fill_factor = 1.0;
  // Radiant power leaving the lens for a full white frame (value 1 on every
  // pixel) with no vignetting, W.
  double white_power_w = 8.0;
  double gamma = 2.2;          // transmission = black + (1 − black) value^gamma
  double black_level = 0.0;    // transmission at value 0 (the LCD leak; 1 / contrast ratio)
  double vignetting_cos_power = 0.0;  // pixel power ∝ cos^n of its field angle
  double color_temperature_k = 6500.0;  // lamp spectrum: blackbody, 400–700 nm band
  // The projector lens: the LCD position is the "distorted" one; the ray
  // leaves along the ideal (pinhole) direction. Centre NaN = LCD centre.
  optics::DistortionParams distortion;
};

enum class ScreenShape { kPlane, kMesh };

struct ScreenParams {
  double distance_m = 1.5;    // D_pl (eq. 2.5)
  double tilt_x_rad = 0.0;    // Φ_pl (eq. 2.6)
  double tilt_y_rad = 0.0;    // Θ_pl
  double reflectance = 0.85;  // Lambertian albedo ρ: L = ρ E / π
  double width_m = 2.0;       // extent along the screen's own x, y axes, centred on (0, 0, D_pl)
  double height_m = 1.5;
  ScreenShape shape = ScreenShape::kPlane;
  // Mesh screens: a spherical bow of this radius (> 0: the edges come
  // towards the projector, a concave screen; 0 = none) plus a ripple
  // amplitude · sin(2π x_screen / period) along the normal.
  double curvature_radius_m = 0.0;
  double waviness_amplitude_m = 0.0;
  double waviness_period_m = 0.1;
  int mesh_cells = 128;  // quads per side
};

struct SensorRigParams {
  optics::CameraParams camera;              // focal_length_m = the true principal distance
  double nominal_focal_length_m = 12e-3;    // F_S = camera focal / nominal
  Eigen::Vector3d position_m = Eigen::Vector3d(0.15, 0.05, 0.02);  // S_P, projector frame
  double phi_rad = 0.0, theta_rad = 0.0, psi_rad = 0.0;           // Φ_s, Θ_s, Ψ_s (1-2-3)
  double focus_distance_m = 0.0;  // object distance in focus; 0 = the screen along the boresight
};

struct LabRigParams {
  ProjectorParams projector;
  ScreenParams screen;
  SensorRigParams sensor;
};

// The truth for one projector point: where its light lands and where the
// sensor sees it.
struct ProjectedPointTruth {
  Eigen::Vector2d projector_px;            // LCD position (continuous image coordinates)
  Eigen::Vector3d screen_point_m;          // hit on the screen, projector frame
  Eigen::Vector3d direction_sensor;        // unit direction of the screen point, sensor frame
  Eigen::Vector2d sensor_ideal_px;         // pinhole image, before the sensor distortion
  Eigen::Vector2d sensor_px;               // where the sensor images it (chief ray, distorted)
  bool on_detector = false;
};

// Validates the rig; throws InputError naming `file` and the key
// (projector.*, screen.*, sensor.*) for non-finite or out-of-range values, a
// screen behind the projector or tilted past the projection cone, a
// projection that spills off the screen, a sensor behind the screen and a
// sensor that cannot see the projected image.
void ValidateLabRig(const LabRigParams& rig, const std::string& file);

class LabRig {
 public:
  // Validates (ValidateLabRig) and builds the Embree scene.
  explicit LabRig(const LabRigParams& params, const std::string& file = "<lab rig>");
  ~LabRig();
  LabRig(const LabRig&) = delete;
  LabRig& operator=(const LabRig&) = delete;

  // Traces projector ray → screen → sensor: Embree finds the screen
  // triangle, the hit is then solved on that triangle in double precision
  // (Embree works in float: ≈ 0.1 µm at 1.5 m ≈ 5e-4 px, too coarse for the
  // 0.001 px truth). nullopt when the ray misses the screen, the point
  // faces away from the sensor, is occluded, or is behind the sensor.
  std::optional<ProjectedPointTruth> TraceProjectorPoint(const Eigen::Vector2d& projector_px) const;

  // Ray (projector frame) leaving the projector through LCD position lcd_px.
  Eigen::Vector3d ProjectorRayDirection(const Eigen::Vector2d& lcd_px) const;
  // LCD position lit along direction d_projector; nullopt if d.z <= 0.
  std::optional<Eigen::Vector2d> LcdFromProjectorDirection(const Eigen::Vector3d& d_projector) const;

  const LabRigParams& params() const { return params_; }
  const optics::Camera& camera() const { return camera_; }
  const optics::Distortion& projector_distortion() const { return projector_distortion_; }
  const Eigen::Matrix3d& R_projector_from_sensor() const { return r_ps_; }
  const Eigen::Vector3d& screen_normal() const { return normal_; }
  double focus_distance_m() const { return focus_distance_m_; }
  double projector_focal_px() const { return params_.projector.focal_length_m / params_.projector.pitch_m; }
  // The Embree scene (RTCScene), committed, for the renderer.
  void* embree_scene() const;

 private:
  struct Embree;
  Eigen::Vector3d ScreenPoint(double a_m, double b_m) const;  // screen surface at local (a, b)
  void BuildScene();

  LabRigParams params_;
  optics::Camera camera_;
  optics::Distortion projector_distortion_;
  Eigen::Matrix3d r_ps_;
  Eigen::Vector3d normal_, axis_a_, axis_b_, centre_;
  double focus_distance_m_ = 0.0;
  std::vector<Eigen::Vector3d> vertices_;  // double-precision copy of the mesh
  std::vector<Eigen::Vector3i> triangles_;
  std::unique_ptr<Embree> embree_;
};

// R1(a) R2(b) R3(c), active elementary rotations (calib/lab_model.h).
Eigen::Matrix3d Euler123(double a, double b, double c);

}  // namespace starsim::sim
