// The simulated detector calibration of Dzamba (2009) chapter 3, end to end
// (scenarios/detector_calibration.h; docs/detector.md, "Calibration").
//
// `starsim run scenarios/detector-calibration.yaml` renders n_dark darks and
// n₁ card positions of n₂ flats through the scenario's detector, streams
// them into the dark reference (eq. 3.3–3.4) and the Healey–Kondepudy gain
// map (eq. 3.5–3.13), and measures the result against the detector's truth:
//   calibration.json   every number below, and the timings
//   calibration.bin    the compact form of section 3.5.1
//   table_3_1.csv/.md  the windowed σ_δ of eq. 3.14 per colour, before/after,
//                      and the fixed pattern left against truth
//   fig_3_3.png        section 3.4.1: e_i against ẽ_i for the pixels of least
//                      and most scatter
//   faint_stars.csv/.png  detection completeness, false detections and
//                      centroid error of faint stars, raw against corrected
//   sweep.csv, sweep_*.png  RMS(K̂ − K) and its floor against n₁, n₂, W, p
//   summary.md         the tables in one page
// `starsim calibrate detector --darks DIR --flats DIR` runs the same
// calibration and outputs (less the truth) on captured or written frames.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/dark_fpn.h"
#include "scenarios/scenario.h"

namespace starsim::scenarios {

// The calibration card as the camera sees it after each move (section 3.3).
struct CardSpec {
  double level_fraction = 0.4;   // mean signal, fraction of the full well
  double level_spread = 0.25;    // relative change of the level between positions, uniform ±
  double gradient = 0.3;         // linear fall-off across the sensor, random direction each position
  double vignetting = -0.3;      // camera-fixed curvature (FlatIllumination::curvature)
  double ripple_amplitude = 0.03, ripple_period_px = 400;  // texture that moves with the card
  double shift_px = 300;         // card shift per position, uniform in ±shift_px
  std::array<double, 3> lamp_rgb = {0.8, 1.0, 0.6};
};

struct DetectorCalibrationScenario {
  std::string source_name, canonical_text;
  SkyScenario sky;  // camera, detector, exposure and the star field of the evaluation
  uint64_t seed = 1;
  int threads = 0;
  int dark_frames = 100;
  bool sigma_clip = false;
  int positions = 56, frames_per_position = 4;
  calib::FpnOptions fpn;
  CardSpec card;
  double dark_step_dn = 0.5;
  int gain_bytes = 1;
  bool write_frames = false;
  int check_frames = 16, star_frames = 20;
  struct Sweep {
    bool enabled = false;
    int size_px = 384;
    std::vector<int> positions, frames_per_position, window_px;
    std::vector<double> outlier_p;
  } sweep;
};

DetectorCalibrationScenario ParseDetectorCalibrationScenario(const std::string& yaml_text, const std::string& source_name);
DetectorCalibrationScenario LoadDetectorCalibrationScenario(const std::string& path);
DetectorCalibrationScenario DefaultDetectorCalibrationScenario();  // scenarios/detector-calibration.yaml, embedded

using CalibrationProgress = std::function<void(const std::string& stage, int done, int total)>;

// Renders, calibrates and evaluates; returns the calibration.json content.
nlohmann::json RunDetectorCalibration(const DetectorCalibrationScenario& scenario, const std::filesystem::path& out_dir,
                                      const CalibrationProgress& progress);

// The outputs shared with `calibrate detector` on files: calibration.bin,
// fig_3_3.png and the storage and illumination-check entries of the JSON.
void WriteCalibrationProducts(const calib::DarkReference& dark, const Image<float>& k_hat,
                              const calib::IlluminationCheck& check, double dark_step_dn, int gain_bytes,
                              const std::filesystem::path& out_dir, nlohmann::json* report);

// The Table 3.1 analog (eq. 3.14) on the mean of independent flats: σ_δ
// per colour before (dark removed) and after the gain correction. Writes
// table_3_1.csv and .md, and adds "window_variation" to the report.
void WriteTable31(const std::vector<calib::WindowVariation>& before, const std::vector<calib::WindowVariation>& after,
                  const std::filesystem::path& out_dir, nlohmann::json* report);

}  // namespace starsim::scenarios
