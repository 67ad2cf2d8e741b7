// The ray-traced lab rig (sim/lab_rig.h) against the thesis's analytic model
// (calib/lab_model.h, an independent implementation): issue 6 acceptance 1
// (agreement within 0.001 px over the grid) and 4 (bad rig input).
#include "sim/lab_rig.h"
#include "scenarios/lab_scenario.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "calib/lab_model.h"
#include "core/errors.h"
#include "core/units.h"
#include "optics/distortion.h"
#include "sim/lab_patterns.h"

namespace starsim::sim {
namespace {


// An ideal rig in the model's sense (no projector distortion, flat screen)
// that still has every effect the model describes: zoom, keystone from both
// misalignments, sensor distortion about an off-centre OA.
LabRigParams IdealRig() {
  LabRigParams r;
  r.projector.focal_length_m = 22.1e-3 * 1.013;  // F_P = 1.013 (zoom)
  r.screen.distance_m = 1.5;
  r.screen.tilt_x_rad = 2.0 * kRadPerDeg;
  r.screen.tilt_y_rad = -3.0 * kRadPerDeg;
  r.sensor.position_m = Eigen::Vector3d(0.15, 0.05, 0.02);
  r.sensor.phi_rad = 1.8 * kRadPerDeg;
  r.sensor.theta_rad = -5.5 * kRadPerDeg;
  r.sensor.psi_rad = 0.7 * kRadPerDeg;
  r.sensor.camera.focal_length_m = 12e-3 * 0.994;  // F_S = 0.994
  r.sensor.camera.distortion.model = optics::DistortionModel::kThesisRadial;
  r.sensor.camera.distortion.k = 0.03;
  r.sensor.camera.distortion.center_x_px = 1310.0;
  r.sensor.camera.distortion.center_y_px = 960.0;
  return r;
}


// Largest sensor-position difference between ray tracing and the model
// over the 20 × 15 grid of Table 2.2 plus the LCD corners.
double WorstDifferencePx(const LabRigParams& params, double* worst_direction_rad) {
  const LabRig rig(params);
  const calib::LabParams lp = scenarios::LabParamsFromRig(params);
  const calib::LabModelConstants c;
  auto points = GridPoints(1024, 768, 20, 15);
  for (double u : {0.0, 1024.0}) {
    for (double v : {0.0, 768.0}) points.emplace_back(u, v);
  }
  double worst = 0.0, worst_dir = 0.0;
  for (const auto& p : points) {
    const auto truth = rig.TraceProjectorPoint(p);
    EXPECT_TRUE(truth.has_value());
    if (!truth) continue;
    EXPECT_TRUE(truth->on_detector);
    Eigen::Vector2d model;
    EXPECT_TRUE(calib::ForwardImagedSensorPx(lp, c, p, &model));
    worst = std::max(worst, (model - truth->sensor_px).norm());
    Eigen::Vector3d dir;
    EXPECT_TRUE(calib::ForwardSensorDirection(lp, c, p.x(), p.y(), &dir));
    worst_dir = std::max(worst_dir, dir.cross(truth->direction_sensor).norm());
  }
  if (worst_direction_rad) *worst_direction_rad = worst_dir;
  return worst;
}

TEST(LabRig, RayTracedGridMatchesTheThesisForwardModel) {
  double worst_dir = 0.0;
  const double worst = WorstDifferencePx(IdealRig(), &worst_dir);
  std::printf("ideal rig, 304 points: worst |ray traced - model| = %.3g px, direction %.3g rad\n", worst, worst_dir);
  EXPECT_LT(worst, 1e-3);  // issue 6, acceptance 1
  EXPECT_LT(worst_dir, 1e-3 * 2.2e-6 / 12e-3);
}

TEST(LabRig, FlatMeshScreenAlsoMatches) {
  LabRigParams r = IdealRig();
  r.screen.shape = ScreenShape::kMesh;
  r.screen.mesh_cells = 64;
  EXPECT_LT(WorstDifferencePx(r, nullptr), 1e-3);
}

TEST(LabRig, CurvedScreenDepartsFromTheModel) {
  // A 30 m bow sags 0.25 mm at 0.12 m from the centre: the sensor, 0.15 m to
  // the side, sees the point displaced by ≈ 0.25 mm × 0.1 / 1.5 m ≈ 0.1 px.
  LabRigParams r = IdealRig();
  r.screen.shape = ScreenShape::kMesh;
  r.screen.curvature_radius_m = 30.0;
  r.screen.mesh_cells = 256;
  const double worst = WorstDifferencePx(r, nullptr);
  std::printf("curved screen (R = 30 m): worst |ray traced - model| = %.3g px\n", worst);
  EXPECT_GT(worst, 0.02);
}

// The extended model (calib/lab_model.h: projector k1_P, k2_P, screen bow
// kappa_pl = 1/R) against the ray tracer on a rig with both: agreement to the
// mesh's faceting (cells 2 m / 512 = 3.9 mm: flat-facet sag l²/8R = 0.24 µm,
// ≈ 1e-3 px seen from 0.15 m beside the projector), and its inverse.
TEST(LabRig, ExtendedModelMatchesADistortedProjectorAndACurvedScreen) {
  LabRigParams r = IdealRig();
  r.projector.distortion.model = optics::DistortionModel::kBrownConrady;
  r.projector.distortion.k1 = 0.25;
  r.projector.distortion.k2 = -0.3;
  r.screen.shape = ScreenShape::kMesh;
  r.screen.curvature_radius_m = 8.0;
  r.screen.mesh_cells = 512;
  const LabRig rig(r);
  const calib::LabParams lp = scenarios::LabParamsFromRig(r);
  const calib::LabExtParams ext{0.25, -0.3, 1.0 / 8.0};
  const calib::LabModelConstants c;
  double worst = 0, worst_thesis = 0, worst_inverse = 0;
  for (const auto& p : GridPoints(1024, 768, 20, 15)) {
    const auto truth = rig.TraceProjectorPoint(p);
    ASSERT_TRUE(truth.has_value());
    Eigen::Vector2d model, thesis, back;
    ASSERT_TRUE(calib::ForwardImagedSensorPx(lp, ext, c, p, &model));
    ASSERT_TRUE(calib::ForwardImagedSensorPx(lp, c, p, &thesis));
    ASSERT_TRUE(calib::InverseProjectorPx(lp, ext, c, model, &back));
    worst = std::max(worst, (model - truth->sensor_px).norm());
    worst_thesis = std::max(worst_thesis, (thesis - truth->sensor_px).norm());
    worst_inverse = std::max(worst_inverse, (back - p).norm());
  }
  std::printf("distorted projector + R = 8 m screen: worst |ray traced - model| extended %.3g px, thesis %.3g px; "
              "inverse %.3g px\n", worst, worst_thesis, worst_inverse);
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(worst_thesis, 1.0);
  EXPECT_LT(worst_inverse, 1e-8);
}

TEST(LabRig, ProjectorRayInvertsToItsLcdPosition) {
  LabRigParams r = IdealRig();
  r.projector.distortion.model = optics::DistortionModel::kBrownConrady;
  r.projector.distortion.k1 = -0.05;
  const LabRig rig(r);
  for (double u : {3.0, 512.0, 1000.0}) {
    for (double v : {10.0, 700.0}) {
      const auto back = rig.LcdFromProjectorDirection(rig.ProjectorRayDirection({u, v}));
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x(), u, 1e-9);
      EXPECT_NEAR(back->y(), v, 1e-9);
    }
  }
}

// Acceptance 4: each bad rig is rejected naming its key.
void ExpectRejected(const LabRigParams& r, const std::string& key_part, const std::string& problem_part) {
  try {
    const LabRig rig(r, "rig.yaml");
    ADD_FAILURE() << "accepted a bad rig (expected " << key_part << ")";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rig.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(key_part), std::string::npos) << what;
    EXPECT_NE(what.find(problem_part), std::string::npos) << what;
    std::printf("rejected: %s\n", what.c_str());
  }
}

TEST(LabRig, RejectsBadRigs) {
  LabRigParams r = IdealRig();
  r.screen.distance_m = -1.5;
  ExpectRejected(r, "screen.distance_m", "behind the projector");
  r = IdealRig();
  r.screen.tilt_y_rad = 86.0 * kRadPerDeg;
  ExpectRejected(r, "screen.tilt", "projection cone");
  r = IdealRig();
  r.sensor.position_m = Eigen::Vector3d(0.1, 0.0, 2.5);
  ExpectRejected(r, "sensor.position_m", "behind the screen");
  r = IdealRig();
  r.sensor.theta_rad = 170.0 * kRadPerDeg;
  ExpectRejected(r, "sensor.euler_123_deg", "cannot see");
  r = IdealRig();
  r.sensor.psi_rad = std::nan("");
  ExpectRejected(r, "sensor.euler_123_deg[2]", "not finite");
  r = IdealRig();
  r.screen.tilt_x_rad = std::numeric_limits<double>::infinity();
  ExpectRejected(r, "screen.tilt_x_deg", "not finite");
  r = IdealRig();
  r.screen.width_m = 0.3;
  ExpectRejected(r, "screen.width_m", "spills off");
  r = IdealRig();
  r.projector.fill_factor = 0.0;
  ExpectRejected(r, "projector.fill_factor", "out of range");
}

}  // namespace
}  // namespace starsim::sim
