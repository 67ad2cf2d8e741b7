// The lens-survey scenario (kind: lens-survey; docs/lens_survey.md): render
// the chapter 4 pinhole survey with sim/lens_rig.h, fit every PSF with
// calib/psf_survey.h, fit the 13-parameter model with
// calib/lens_calibration.h, and report recovered against truth.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calib/lens_calibration.h"
#include "calib/psf_survey.h"
#include "sim/lens_rig.h"

namespace starsim::scenarios {

struct LensSurveyScenario {
  std::string source_name = "<default>";
  sim::LensRigConfig rig;
  calib::PsfSurveyOptions survey;
  calib::LensCalibrationOptions fit;
  int map_cells_x = 24, map_cells_y = 18;
  bool write_frames = false;  // FITS frames + angles.csv for `starsim calibrate lens`
  int threads = 0;
};

// Throws InputError naming the file, key, value and accepted range.
LensSurveyScenario ParseLensSurveyScenario(const std::string& yaml_text, const std::string& source_name);

// The model's known optics for a rig (its design values and lamp nodes).
calib::LensSurveyOptics OpticsForRig(const sim::LensRig& rig);
calib::LensParams TruthOfRig(const sim::LensRigConfig& config);

struct LensSurveySummary {
  int images = 0, ok = 0;
  double render_s = 0, survey_s = 0, model_s = 0;
  calib::LensCalibrationResult result;
  std::vector<std::string> acceptance;  // one line per acceptance check, "PASS ..." / "FAIL ..."
};

using LensProgress = std::function<void(const std::string& stage, int done, int total)>;
LensSurveySummary RunLensSurvey(const LensSurveyScenario& sc, const std::string& out_dir, const LensProgress& progress);

// Writes report.md, recovered.csv, survey.csv, psf_lut.csv, the σx/σy/ρxy
// maps and residuals.png into out_dir (every file atomically). truth may be
// null (captured frames). Returns the acceptance lines (empty without truth).
std::vector<std::string> WriteLensReport(const std::string& out_dir, const std::string& title,
                                         const calib::LensSurveyOptics& optics,
                                         const std::vector<calib::SurveyRecord>& records,
                                         const calib::LensCalibrationResult& result, const calib::LensParams* truth,
                                         const std::string& timing_text, int map_cells_x, int map_cells_y);

// `starsim run FILE` for kind lens-survey.
int RunLensSurveyFile(const std::string& path, const std::string& out_dir, std::optional<int> threads);

}  // namespace starsim::scenarios
