// `starsim lab calibrate` (scenarios/lab_calibrate.h, docs/lab_calibration.md):
// the thesis's lab calibration end to end (Dzamba 2009 sections 2.3–2.4) on
// the ray-traced rig of a lab scenario, or on captured grid frames.
//
//  1. For each grid of Table 2.2, project and image the grid points: either
//     one point per frame (the thesis) or all points in ⌈log₂(N+1)⌉ + 2
//     binary-coded frames (an all-on frame gives the positions, frame k
//     lights the points whose code n + 1 has bit k set, a last frame lights
//     the odd-parity codes as a check), decoded per detection;
//  2. centroid every spot (calib/detection.h MeasureStars);
//  3. fit the thesis's 14-parameter model (and the extended one) by eq. 2.36
//     (calib/lab_calibration.h), report Table 2.3's residuals and, with the
//     rig's truth, the placement error: where the fitted inverse model puts
//     a star against where the rig's ray tracer says it lands;
//  4. place the mock triangle of section 2.4.2 with the fitted inverse model
//     in 100 rotations, render, centroid and compare arc lengths and
//     dihedral angles (Table 2.4, Figs 2.8–2.9).
// Frames are rendered as the spots alone inside windows around them plus one
// frame of the LCD leak (black level) rendered once (sim/lab_render.h: a
// frame is linear in the pixel powers), then the full detector chain.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "calib/lab_calibration.h"
#include "calib/mock_pattern.h"
#include "scenarios/lab_scenario.h"

namespace starsim::scenarios {

enum class LabMatching { kBinaryCoded, kOnePerFrame };

struct LabCalibrateOptions {
  std::vector<std::array<int, 2>> grids = {{8, 6}, {12, 9}, {16, 12}, {20, 15}};  // Table 2.2 (columns, rows)
  LabMatching matching = LabMatching::kBinaryCoded;
  bool extended = true;              // also fit the extended model (projector k1, k2, screen bow)
  int mock_steps = 100;              // section 2.4.2; 0 = no mock-pattern test
  double mock_radius_fraction = 0.35;  // triangle circumradius / (detector height / 2)
  int multistarts = 4;
  double match_radius_px = 4.0;      // a spot in a coded frame belongs to a reference detection within this
  std::string frames_dir;            // captured grid frames (FITS) instead of rendering; no truth
  bool write_frames = false;         // write the rendered grid frames to <out>/frames (the names frames_dir reads)
  // Samples per pixel of the spot renders: the renderer's Monte Carlo noise
  // on the screen-door pattern adds centroid noise (≈ 0.025 px at 16 spp),
  // which the fit averages over the grid but a mock star carries whole; a
  // mock frame has three spots, so it gets more. 0 = the scenario's.
  int grid_samples_per_pixel = 0;
  int mock_samples_per_pixel = 256;
  int threads = 0;
};

// One grid density fitted with one model (a Table 2.3 row).
struct LabGridResult {
  int columns = 0, rows = 0, points = 0, frames = 0;
  int matched = 0, missing = 0, unmatched_detections = 0;
  double seconds_imaging = 0;        // render + detector + centroiding
  double centroid_sigma_px = 0;      // median of the centroids' reported σ (per axis)
  calib::LabFitResult fit;
  std::vector<calib::LabPoint> used_points;  // what the fit saw
  bool has_truth = false;
  double placement_mean_rad = 0, placement_max_rad = 0, placement_rms_rad = 0;  // against the ray-traced truth
  std::vector<Eigen::Vector2d> eval_projector_px;  // the placement test points (a 25 × 19 grid)
  std::vector<double> placement_rad;
};

struct LabMockResult {
  int steps = 0;
  calib::MockPatternStats measured;  // imaged and centroided, as the thesis
  calib::MockPatternStats placed;    // the ray-traced landing points (no centroid noise)
  std::vector<double> arc_error_rad, dihedral_error_rad;  // per step: the mean over the triple of |error|, measured
};

struct LabCalibrateSummary {
  std::vector<LabGridResult> thesis, extended;  // per grid
  LabMockResult mock;
  double seconds = 0;
  int frames_imaged = 0;
};

LabCalibrateSummary RunLabCalibration(const LabScenario& scenario, const LabCalibrateOptions& options,
                                      const std::filesystem::path& out_dir,
                                      const std::function<void(const std::string&)>& progress);

// The binary code of section "1." above: frame 0 lights every point, frame
// k = 1..B the points whose code (index + 1) has bit k − 1 set, frame B + 1
// the codes of odd parity. B = ⌈log₂(N + 1)⌉.
std::vector<std::vector<int>> BinaryCodedFrames(int points);
// Decodes: for each reference detection (frame 0), lit[k] says whether frame
// k has a detection there. Returns the point index or −1 (bad code or parity).
int DecodeBinary(const std::vector<bool>& lit, int points);

}  // namespace starsim::scenarios
