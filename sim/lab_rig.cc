#include "sim/lab_rig.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/units.h"

namespace starsim::sim {
namespace {


std::string Deg(double rad) { return FormatValue(rad * kDegPerRad); }

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + "]";
}

void CheckRange(const std::string& file, const std::string& key, double v, double lo, double hi,
                bool lo_open = false, bool hi_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    throw InputError(file, key, std::isfinite(v) ? "out of range" : "not finite", FormatValue(v),
                     std::string(lo_open ? "(" : "[") + FormatValue(lo) + ", " + FormatValue(hi) + (hi_open ? ")" : "]"));
  }
}

void CheckAngle(const std::string& file, const std::string& key, double rad, double max_deg, bool open) {
  if (!std::isfinite(rad)) throw InputError(file, key, "not finite", FormatValue(rad), "a finite angle in degrees");
  CheckRange(file, key, rad * kDegPerRad, -max_deg, max_deg, open, open);
}

void CheckDistortion(const std::string& file, const std::string& key, const optics::DistortionParams& d) {
  for (double v : {d.k, d.k1, d.k2, d.k3, d.p1, d.p2}) {
    if (!std::isfinite(v)) throw InputError(file, key, "coefficient not finite", FormatValue(v), "finite numbers");
  }
  CheckRange(file, key + ".k", d.k, -1.0, 1.0);
  CheckRange(file, key + ".k1", d.k1, -1.0, 1.0);
}

void CheckParameters(const LabRigParams& rig, const std::string& f) {
  const auto& p = rig.projector;
  CheckRange(f, "projector.width_px", p.width_px, 1, 16384);
  CheckRange(f, "projector.height_px", p.height_px, 1, 16384);
  CheckRange(f, "projector.pitch_um", p.pitch_m * 1e6, 0.1, 1000.0);
  CheckRange(f, "projector.focal_length_mm", p.focal_length_m * 1e3, 0.0, 10000.0, true);
  CheckRange(f, "projector.nominal_focal_length_mm", p.nominal_focal_length_m * 1e3, 0.0, 10000.0, true);
  CheckRange(f, "projector.fill_factor", p.fill_factor, 0.0, 1.0, true);
  CheckRange(f, "projector.white_power_w", p.white_power_w, 0.0, 1e6);
  CheckRange(f, "projector.gamma", p.gamma, 0.0, 10.0, true);
  CheckRange(f, "projector.black_level", p.black_level, 0.0, 1.0, false, true);
  CheckRange(f, "projector.vignetting_cos_power", p.vignetting_cos_power, 0.0, 20.0);
  CheckRange(f, "projector.color_temperature_k", p.color_temperature_k, 1000.0, 40000.0);
  CheckDistortion(f, "projector.distortion", p.distortion);

  const auto& s = rig.screen;
  if (!std::isfinite(s.distance_m)) throw InputError(f, "screen.distance_m", "not finite", FormatValue(s.distance_m), "(0, 1000] m");
  if (s.distance_m <= 0.0) {
    throw InputError(f, "screen.distance_m", "the screen is behind the projector", FormatValue(s.distance_m),
                     "(0, 1000] m in front of the projector");
  }
  CheckRange(f, "screen.distance_m", s.distance_m, 0.0, 1000.0, true);
  CheckAngle(f, "screen.tilt_x_deg", s.tilt_x_rad, 90.0, true);
  CheckAngle(f, "screen.tilt_y_deg", s.tilt_y_rad, 90.0, true);
  CheckRange(f, "screen.reflectance", s.reflectance, 0.0, 1.0);
  CheckRange(f, "screen.width_m", s.width_m, 0.0, 1000.0, true);
  CheckRange(f, "screen.height_m", s.height_m, 0.0, 1000.0, true);
  CheckRange(f, "screen.mesh_cells", s.mesh_cells, 1, 4096);
  CheckRange(f, "screen.curvature_radius_m", s.curvature_radius_m, 0.0, 1e6);
  if (s.curvature_radius_m > 0.0 && s.curvature_radius_m <= 0.5 * std::hypot(s.width_m, s.height_m)) {
    throw InputError(f, "screen.curvature_radius_m", "smaller than half the screen diagonal",
                     FormatValue(s.curvature_radius_m),
                     "0 (flat) or > " + FormatValue(0.5 * std::hypot(s.width_m, s.height_m)) + " m");
  }
  CheckRange(f, "screen.waviness_amplitude_mm", s.waviness_amplitude_m * 1e3, -1000.0, 1000.0);
  CheckRange(f, "screen.waviness_period_mm", s.waviness_period_m * 1e3, 0.0, 1e6, true);

  const auto& z = rig.sensor;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(z.position_m[i])) {
      throw InputError(f, "sensor.position_m", "not finite", Vec(z.position_m), "finite metres");
    }
  }
  CheckAngle(f, "sensor.euler_123_deg[0]", z.phi_rad, 360.0, false);
  CheckAngle(f, "sensor.euler_123_deg[1]", z.theta_rad, 360.0, false);
  CheckAngle(f, "sensor.euler_123_deg[2]", z.psi_rad, 360.0, false);
  CheckRange(f, "sensor.focus_distance_m", z.focus_distance_m, 0.0, 1e6);
  CheckRange(f, "sensor.nominal_focal_length_mm", z.nominal_focal_length_m * 1e3, 0.0, 10000.0, true);
  const auto& c = z.camera;
  CheckRange(f, "sensor.camera.width_px", c.width_px, 1, 65536);
  CheckRange(f, "sensor.camera.height_px", c.height_px, 1, 65536);
  CheckRange(f, "sensor.camera.pitch_um", c.pitch_m * 1e6, 0.1, 100.0);
  CheckRange(f, "sensor.camera.focal_length_mm", c.focal_length_m * 1e3, 0.5, 10000.0);
  CheckRange(f, "sensor.camera.aperture_mm", c.aperture_diameter_m * 1e3, 0.0, 5000.0, true);
  CheckRange(f, "sensor.camera.transmission", c.optics_transmission, 0.0, 1.0, true);
  CheckDistortion(f, "sensor.camera.distortion", c.distortion);
}

}  // namespace

Eigen::Matrix3d Euler123(double a, double b, double c) {
  const Eigen::Matrix3d r1 = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d r2 = Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r3 = Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return r1 * r2 * r3;  // AngleAxis gives the active matrices R1, R2, R3
}

struct LabRig::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

void ValidateLabRig(const LabRigParams& rig, const std::string& f) {
  CheckParameters(rig, f);
  // Geometry, against the flat screen plane (a mesh bows by far less than
  // the margins here).
  const Eigen::Matrix3d r_pl = Euler123(rig.screen.tilt_x_rad, rig.screen.tilt_y_rad, 0.0);
  const Eigen::Vector3d n = r_pl.col(2), ea = r_pl.col(0), eb = r_pl.col(1);
  const Eigen::Vector3d centre(0, 0, rig.screen.distance_m);
  const auto& p = rig.projector;
  optics::DistortionParams pd = p.distortion;
  if (!std::isfinite(pd.center_x_px)) pd.center_x_px = 0.5 * p.width_px;
  if (!std::isfinite(pd.center_y_px)) pd.center_y_px = 0.5 * p.height_px;
  const optics::Distortion dist(pd, p.focal_length_m / p.pitch_m);
  auto ray = [&](double u, double v) {
    const Eigen::Vector2d ideal = dist.IdealFromDistorted({u, v});
    return Eigen::Vector3d((ideal.x() - 0.5 * p.width_px) * p.pitch_m, (ideal.y() - 0.5 * p.height_px) * p.pitch_m,
                           p.focal_length_m);
  };
  std::vector<Eigen::Vector3d> hits;
  const double corners[5][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.5}};
  for (const auto& c : corners) {
    const Eigen::Vector3d d = ray(c[0] * p.width_px, c[1] * p.height_px);
    const double dn = d.dot(n);
    if (!(dn > 1e-9 * d.norm())) {
      throw InputError(f, "screen.tilt_x_deg/tilt_y_deg",
                       "the screen is tilted past the projection cone: the ray of LCD corner (" +
                           FormatValue(c[0] * p.width_px) + ", " + FormatValue(c[1] * p.height_px) +
                           ") never reaches it (it is behind the projector)",
                       Deg(rig.screen.tilt_x_rad) + ", " + Deg(rig.screen.tilt_y_rad),
                       "tilts whose screen plane faces every projector ray");
    }
    const Eigen::Vector3d hit = d * (n.dot(centre) / dn);
    const double a = (hit - centre).dot(ea), b = (hit - centre).dot(eb);
    if (std::fabs(a) > 0.5 * rig.screen.width_m || std::fabs(b) > 0.5 * rig.screen.height_m) {
      throw InputError(f, "screen.width_m/height_m", "the projected frame spills off the screen (corner at " +
                           FormatValue(a) + ", " + FormatValue(b) + " m from its centre)",
                       FormatValue(rig.screen.width_m) + " x " + FormatValue(rig.screen.height_m),
                       "a screen larger than the projected frame");
    }
    hits.push_back(hit);
  }
  const auto& z = rig.sensor;
  if (n.dot(z.position_m - centre) >= 0.0) {
    throw InputError(f, "sensor.position_m", "the sensor is behind the screen (on the side away from the projector)",
                     Vec(z.position_m), "a position on the projector's side of the screen plane");
  }
  const optics::Camera cam(z.camera);
  const Eigen::Matrix3d r_sp = Euler123(z.phi_rad, z.theta_rad, z.psi_rad).transpose();
  int seen = 0;
  std::string where;
  for (const auto& h : hits) {
    const auto px = cam.PixelFromSensorDirection(r_sp * (h - z.position_m));
    if (px && cam.InsideDetector(*px)) ++seen;
    if (where.empty()) {
      where = px ? "(" + FormatValue(px->x()) + ", " + FormatValue(px->y()) + ") px" : "behind the sensor";
    }
  }
  if (seen == 0) {
    throw InputError(f, "sensor.euler_123_deg", "the sensor cannot see the projected image (its top-left corner lands " +
                         where + "; the detector is " + std::to_string(z.camera.width_px) + " x " +
                         std::to_string(z.camera.height_px) + " px)",
                     Deg(z.phi_rad) + ", " + Deg(z.theta_rad) + ", " + Deg(z.psi_rad),
                     "a pose that puts the projected frame on the detector");
  }
}

LabRig::LabRig(const LabRigParams& params, const std::string& file)
    : params_(params),
      camera_((ValidateLabRig(params, file), params.sensor.camera)),
      projector_distortion_(
          [&] {
            optics::DistortionParams d = params.projector.distortion;
            if (!std::isfinite(d.center_x_px)) d.center_x_px = 0.5 * params.projector.width_px;
            if (!std::isfinite(d.center_y_px)) d.center_y_px = 0.5 * params.projector.height_px;
            return d;
          }(),
          params.projector.focal_length_m / params.projector.pitch_m),
      r_ps_(Euler123(params.sensor.phi_rad, params.sensor.theta_rad, params.sensor.psi_rad)) {
  const Eigen::Matrix3d r_pl = Euler123(params.screen.tilt_x_rad, params.screen.tilt_y_rad, 0.0);
  axis_a_ = r_pl.col(0);
  axis_b_ = r_pl.col(1);
  normal_ = r_pl.col(2);  // eq. 2.6
  centre_ = Eigen::Vector3d(0, 0, params.screen.distance_m);
  focus_distance_m_ = params.sensor.focus_distance_m;
  if (focus_distance_m_ <= 0.0) {
    // The flat screen along the sensor boresight.
    const Eigen::Vector3d axis = r_ps_.col(2);
    focus_distance_m_ = normal_.dot(centre_ - params.sensor.position_m) / normal_.dot(axis);
    if (!(focus_distance_m_ > 0.0)) focus_distance_m_ = (centre_ - params.sensor.position_m).norm();
  }
  BuildScene();
}

LabRig::~LabRig() = default;

void* LabRig::embree_scene() const { return embree_->scene; }

Eigen::Vector3d LabRig::ScreenPoint(double a, double b) const {
  const auto& s = params_.screen;
  double h = 0.0;  // along the normal, away from the projector
  if (s.curvature_radius_m > 0.0) {
    const double rc = s.curvature_radius_m;
    h -= rc - std::sqrt(rc * rc - a * a - b * b);  // concave: edges towards the projector
  }
  if (s.waviness_amplitude_m != 0.0) h += s.waviness_amplitude_m * std::sin(2.0 * M_PI * a / s.waviness_period_m);
  return centre_ + a * axis_a_ + b * axis_b_ + h * normal_;
}

void LabRig::BuildScene() {
  const auto& s = params_.screen;
  const int cells = s.shape == ScreenShape::kPlane ? 1 : s.mesh_cells;
  vertices_.clear();
  triangles_.clear();
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      vertices_.push_back(ScreenPoint(s.width_m * (static_cast<double>(i) / cells - 0.5),
                                      s.height_m * (static_cast<double>(j) / cells - 0.5)));
    }
  }
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const int v00 = j * (cells + 1) + i, v10 = v00 + 1, v01 = v00 + cells + 1, v11 = v01 + 1;
      triangles_.emplace_back(v00, v10, v11);
      triangles_.emplace_back(v00, v11, v01);
    }
  }
  embree_ = std::make_unique<Embree>();
  embree_->device = rtcNewDevice(nullptr);
  STARSIM_CHECK(embree_->device != nullptr);
  embree_->scene = rtcNewScene(embree_->device);
  rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), vertices_.size()));
  for (size_t k = 0; k < vertices_.size(); ++k) {
    for (int c = 0; c < 3; ++c) vb[3 * k + c] = static_cast<float>(vertices_[k][c]);
  }
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), triangles_.size()));
  for (size_t k = 0; k < triangles_.size(); ++k) {
    for (int c = 0; c < 3; ++c) ib[3 * k + c] = static_cast<unsigned>(triangles_[k][c]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(embree_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(embree_->scene);
}

Eigen::Vector3d LabRig::ProjectorRayDirection(const Eigen::Vector2d& lcd_px) const {
  const auto& p = params_.projector;
  const Eigen::Vector2d ideal = projector_distortion_.IdealFromDistorted(lcd_px);
  return Eigen::Vector3d((ideal.x() - 0.5 * p.width_px) * p.pitch_m, (ideal.y() - 0.5 * p.height_px) * p.pitch_m,
                         p.focal_length_m);
}

std::optional<Eigen::Vector2d> LabRig::LcdFromProjectorDirection(const Eigen::Vector3d& d) const {
  if (!(d.z() > 0.0)) return std::nullopt;
  const auto& p = params_.projector;
  const double f_px = projector_focal_px();
  const Eigen::Vector2d ideal(0.5 * p.width_px + f_px * d.x() / d.z(), 0.5 * p.height_px + f_px * d.y() / d.z());
  return projector_distortion_.DistortedFromIdeal(ideal);
}

std::optional<ProjectedPointTruth> LabRig::TraceProjectorPoint(const Eigen::Vector2d& lcd_px) const {
  const Eigen::Vector3d d = ProjectorRayDirection(lcd_px);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = rh.ray.org_y = rh.ray.org_z = 0.0f;
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(embree_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  // Solve the hit on Embree's triangle in double precision.
  const Eigen::Vector3i& tri = triangles_[rh.hit.primID];
  const Eigen::Vector3d& v0 = vertices_[tri[0]];
  const Eigen::Vector3d n_tri = (vertices_[tri[1]] - v0).cross(vertices_[tri[2]] - v0);
  const double dn = n_tri.dot(d);
  if (dn == 0.0) return std::nullopt;
  const double t = n_tri.dot(v0) / dn;
  if (!(t > 0.0)) return std::nullopt;
  ProjectedPointTruth out;
  out.projector_px = lcd_px;
  out.screen_point_m = t * d;
  const Eigen::Vector3d to_point = out.screen_point_m - params_.sensor.position_m;
  // Lambertian front face only: the sensor must look at the side the light arrives on.
  if ((n_tri.dot(to_point) > 0.0) != (dn > 0.0)) return std::nullopt;
  // Nothing between the sensor and the point (a wavy or curved screen can hide it).
  RTCRay occ{};
  occ.org_x = static_cast<float>(params_.sensor.position_m.x());
  occ.org_y = static_cast<float>(params_.sensor.position_m.y());
  occ.org_z = static_cast<float>(params_.sensor.position_m.z());
  occ.dir_x = static_cast<float>(to_point.x());
  occ.dir_y = static_cast<float>(to_point.y());
  occ.dir_z = static_cast<float>(to_point.z());
  occ.tnear = 0.0f;
  occ.tfar = 1.0f - 1e-4f;
  occ.mask = 0xFFFFFFFFu;
  rtcOccluded1(embree_->scene, &context, &occ);
  if (occ.tfar < 0.0f) return std::nullopt;  // Embree sets tfar = -inf when occluded
  const Eigen::Vector3d ds = r_ps_.transpose() * to_point;
  if (!(ds.z() > 0.0)) return std::nullopt;
  out.direction_sensor = ds.normalized();
  const double f_px = camera_.focal_length_px();
  const Eigen::Vector2d c = camera_.principal_point_px();
  out.sensor_ideal_px = c + f_px * Eigen::Vector2d(ds.x() / ds.z(), ds.y() / ds.z());
  out.sensor_px = camera_.distortion().DistortedFromIdeal(out.sensor_ideal_px);
  out.on_detector = camera_.InsideDetector(out.sensor_px);
  return out;
}

}  // namespace starsim::sim
