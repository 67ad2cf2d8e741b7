// Lab rig scenarios (scenarios/lab_scenario.h): the YAML file of
// `starsim lab render` (docs/lab.md documents every key; the embedded
// default is scenarios/default_lab.yaml) and the run that renders its frames
// with their truth.
//
// Per frame N (zero-padded):
//   <prefix>_NNNN.fits / .exr / .png / _preview.png   as `starsim render` (sky frames)
//   <prefix>_NNNN_truth.csv    one row per projected point (projector, screen,
//                              sensor positions, sensor-frame direction, model prediction)
//   <prefix>_NNNN_truth.json   rig, the 14 lab parameters of the truth, seed, hash, version
// and once per run:
//   <prefix>_projector_NNNN.png   the 16-bit projector image of each frame (if "projector" in formats)
//   rig_view.png                  the rig as the sensor sees it under a white projector frame
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/lab_model.h"
#include "detector/detector_model.h"
#include "scenarios/scenario.h"
#include "sim/lab_rig.h"

namespace starsim::scenarios {

enum class LabPatternKind { kGrid, kTriangle, kImage, kUniform };

struct LabPatternSpec {
  LabPatternKind kind = LabPatternKind::kGrid;
  int columns = 8, rows = 6;        // Table 2.2 grids: 8x6, 12x9, 16x12, 20x15
  double span = 0.8;                // of the projection area (section 2.3.2)
  bool one_point_per_frame = false;
  double sigma_px = 1.5;            // BVN spot (eq. 2.30–2.32), projector pixels
  double rho = 0.0;
  double amplitude = 1.0;
  double background = 0.0;          // light level between spots
  bool linearize = true;            // undo the LCD gamma so the light is the BVN
  int triangle_steps = 100;         // section 2.4.2
  double triangle_radius_fraction = 0.35;  // circumradius / (detector height / 2)
  std::string image_path;           // kImage: 16-bit greyscale PNG of the projector's size
  double uniform_value = 1.0;       // kUniform
};

struct LabScenario {
  std::string source_name;
  uint64_t seed = 1;
  int threads = 0;
  int frames = 0;                   // 0 = what the pattern needs
  double exposure_s = 5e-4;
  int samples_per_pixel = 16;
  sim::LabRigParams rig;
  detector::DetectorParams detector;
  LabPatternSpec pattern;
  OutputSpec output;
  std::string canonical_text;
};

LabScenario ParseLabScenario(const std::string& yaml_text, const std::string& source_name);
LabScenario LoadLabScenario(const std::string& path);
LabScenario DefaultLabScenario();
std::string LabScenarioHash(const LabScenario& scenario);

// The rig's truth as the thesis model's 14 parameters (calib/lab_model.h):
// F_P = projector focal / nominal, F_S = camera focal / nominal, S_P and the
// sensor Euler angles, the screen tilts and distance, OA = the sensor
// distortion centre (the principal point when unset) and K (0 unless the
// sensor distortion is thesis_radial). Exact when the projector has no
// distortion, the screen is flat and the sensor distortion is none or
// thesis_radial.
calib::LabParams LabParamsFromRig(const sim::LabRigParams& rig);
calib::LabModelConstants LabConstantsFromRig(const sim::LabRigParams& rig);

// What each frame projects.
struct LabFramePlan {
  std::vector<Eigen::Vector2d> points_projector_px;  // BVN spot centres (empty for image/uniform)
  std::vector<Eigen::Vector2d> desired_sensor_px;    // triangle: where the inverse model aims them
};
std::vector<LabFramePlan> PlanLabFrames(const LabScenario& scenario);

struct LabRunSummary {
  int frames_written = 0;
  double seconds = 0.0;
};

LabRunSummary RunLabScenario(const LabScenario& scenario, const std::filesystem::path& out_dir,
                             const std::function<void(int done, int total)>& progress);

}  // namespace starsim::scenarios
