// `starsim calibrate lens --frames DIR --angles FILE [-o DIR]`: the chapter 4
// lens survey on captured (or `starsim run ... output.frames: true`) frames:
// one pinhole spot per FITS frame, the platform's joint angles per frame in
// a CSV file (name,roll_deg,pitch_deg,yaw_deg; name = the frame's file stem;
// '#' lines are comments; the header line is optional). Frames without an
// angle record and records without a frame are reported and counted; the
// report is that of `starsim run` without truth (scenarios/lens_survey.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "calib/lens_calibration.h"
#include "calib/psf_survey.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/units.h"
#include "detector/fits_io.h"
#include "app/commands.h"
#include "scenarios/lens_survey.h"

namespace starsim::app {

using namespace scenarios;  // NOLINT: the command layer speaks the scenario and study types
namespace {

namespace fs = std::filesystem;

struct LensArgs {
  std::string frames_dir, angles_path, out_dir = "lens-calibration";
  double focal_length_mm = 12.0, f_number = 2.0, collimator_mm = 500.0, source_distance_m = 0.0;
  double lamp_temperature_k = 6000.0, platform_noise_deg = 0.002, initial_iz_um = -14.4, read_noise_e = 2.0;
  int wavelengths_per_channel = 3, window_half_px = 7, threads = 0;
};

// name → angles; throws InputError naming the file and line.
std::map<std::string, calib::PlatformAngles> ReadAngles(const std::string& path) {
  std::istringstream in(ReadFileToString(path));
  std::map<std::string, calib::PlatformAngles> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || line.rfind("name,", 0) == 0) continue;
    std::stringstream ss(line);
    std::string name, field;
    std::getline(ss, name, ',');
    double v[3];
    for (int k = 0; k < 3; ++k) {
      if (!std::getline(ss, field, ',')) {
        throw InputError(path, "line " + std::to_string(number), "needs 4 fields", line, "name,roll_deg,pitch_deg,yaw_deg");
      }
      char* end = nullptr;
      v[k] = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || !std::isfinite(v[k]) || std::fabs(v[k]) > 720) {
        throw InputError(path, "line " + std::to_string(number), "not an angle in degrees", field, "finite, |value| <= 720");
      }
    }
    if (name.empty()) throw InputError(path, "line " + std::to_string(number), "empty image name", line, "a frame file stem");
    if (out.count(name)) throw InputError(path, "line " + std::to_string(number), "duplicate angle record", name, "one record per image");
    out[name] = {v[0] * kRadPerDeg, v[1] * kRadPerDeg, v[2] * kRadPerDeg};
  }
  if (out.empty()) throw InputError(path, "angles", "no angle records", "0", "one line per survey frame");
  return out;
}

// Range checks as InputError (exit status 2, like every bad input).
void CheckLensArgs(const LensArgs& a) {
  auto range = [](const char* key, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      throw InputError("command line", key, "out of range", FormatValue(v), "[" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
    }
  };
  range("--focal-length-mm", a.focal_length_mm, 1, 1000);
  range("--f-number", a.f_number, 1, 22);
  range("--collimator-mm", a.collimator_mm, 10, 1e5);
  range("--source-distance-m", a.source_distance_m, 0, 1e9);
  range("--lamp-k", a.lamp_temperature_k, 1000, 20000);
  range("--wavelengths", a.wavelengths_per_channel, 1, 16);
  range("--platform-noise-deg", a.platform_noise_deg, 0, 1);
  range("--initial-iz-um", a.initial_iz_um, -500, 500);
  range("--read-noise-e", a.read_noise_e, 0, 100);
  range("--window-half", a.window_half_px, 2, 50);
  range("--threads", a.threads, 0, 1024);
  if (a.source_distance_m > 0 && a.source_distance_m < 10 * a.focal_length_mm * 1e-3) {
    range("--source-distance-m", a.source_distance_m, 10 * a.focal_length_mm * 1e-3, 1e9);
  }
}

int RunCalibrateLens(const LensArgs& a) {
  CheckLensArgs(a);
  if (!fs::is_directory(a.frames_dir)) throw InputError(a.frames_dir, "--frames", "not a directory", a.frames_dir, "a directory of FITS frames");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(a.frames_dir)) {
    if (e.path().extension() == ".fits" || e.path().extension() == ".fit") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(a.frames_dir, "--frames", "no FITS frames", "0", ">= 1 .fits file");
  const auto angles = ReadAngles(a.angles_path);
  EnsureWritableDirectory(a.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  calib::PsfSurveyOptions so;
  so.window_half_px = a.window_half_px;
  so.fit.read_noise_e = a.read_noise_e;
  std::vector<calib::SurveyRecord> records(files.size());
  std::vector<detector::FrameMetadata> meta(files.size());
  ParallelFor(static_cast<int64_t>(files.size()), a.threads, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const detector::Frame f = detector::ReadFits(files[i]);
      meta[i] = f.meta;
      const std::string name = files[i].stem().string();
      const auto it = angles.find(name);
      records[i] = calib::MeasurePsf(f, name, it == angles.end() ? std::nullopt : std::optional(it->second), so);
    }
  });
  for (size_t i = 1; i < meta.size(); ++i) {
    if (meta[i].sensor_width_px != meta[0].sensor_width_px || meta[i].sensor_height_px != meta[0].sensor_height_px ||
        meta[i].bayer != meta[0].bayer) {
      throw InputError(files[i].string(), "frame", "sensor size or Bayer phase differs from the first frame",
                       std::to_string(meta[i].sensor_width_px) + "x" + std::to_string(meta[i].sensor_height_px),
                       std::to_string(meta[0].sensor_width_px) + "x" + std::to_string(meta[0].sensor_height_px));
    }
  }
  int orphan_records = 0;
  for (const auto& kv : angles) {
    orphan_records += std::none_of(records.begin(), records.end(), [&](const calib::SurveyRecord& r) { return r.name == kv.first; });
  }
  const double survey_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  calib::LensSurveyOptics o;
  o.focal_length_m = a.focal_length_mm * 1e-3, o.f_number = a.f_number;
  o.pitch_m = meta[0].pitch_x_m;
  o.width_px = meta[0].sensor_width_px, o.height_px = meta[0].sensor_height_px;
  o.bayer = meta[0].bayer;
  o.collimator_focal_length_m = a.collimator_mm * 1e-3;
  o.source_distance_m = a.source_distance_m > 0 ? a.source_distance_m : std::numeric_limits<double>::infinity();
  o.platform_noise_rad = a.platform_noise_deg * kRadPerDeg;
  o.nodes = calib::EqualElectronNodes(BlackbodyPhotonShape(a.lamp_temperature_k), QuantumEfficiency::Default(),
                                      a.wavelengths_per_channel);
  calib::LensCalibrationOptions fo;
  fo.initial[calib::kIz] = a.initial_iz_um * 1e-6;
  fo.threads = a.threads;
  const auto t1 = std::chrono::steady_clock::now();
  const calib::LensCalibrationResult res = calib::FitLensModel(o, &records, fo);
  const double model_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  char timing[400];
  std::snprintf(timing, sizeof timing,
                "Frames `%s`, angles `%s`: %zu frames, %zu angle records (%d without a frame). PSF fits %.2f s; model %.2f s.",
                a.frames_dir.c_str(), a.angles_path.c_str(), files.size(), angles.size(), orphan_records, survey_s, model_s);
  WriteLensReport(a.out_dir, "Lens calibration from captured frames", o, records, res, nullptr, timing, 24, 18);
  const auto counts = calib::CountStatus(records);
  std::printf("starsim: lens calibration of %zu frames: %d ok, %d used, %d excluded; %d angle record(s) without a frame; report in %s/report.md\n",
              files.size(), counts[0], res.images_used, static_cast<int>(files.size()) - res.images_used, orphan_records,
              a.out_dir.c_str());
  return 0;
}

}  // namespace

Command AddCalibrateLensCommand(CLI::App* calibrate) {
  auto a = std::make_shared<LensArgs>();
  auto* lens = calibrate->add_subcommand("lens", "Lens survey: BVN PSF fits and the 13-parameter lens model (thesis chapter 4)");
  lens->add_option("--frames", a->frames_dir, "Directory of survey FITS frames, one pinhole spot each")->required();
  lens->add_option("--angles", a->angles_path, "CSV of platform joint angles: name,roll_deg,pitch_deg,yaw_deg")->required();
  lens->add_option("-o,--output", a->out_dir, "Output directory")->capture_default_str();
  lens->add_option("--focal-length-mm", a->focal_length_mm, "Design focal length")->capture_default_str();
  lens->add_option("--f-number", a->f_number, "Design f-number")->capture_default_str();
  lens->add_option("--collimator-mm", a->collimator_mm, "Collimator focal length (turns L_x, L_y into angles)")->capture_default_str();
  lens->add_option("--source-distance-m", a->source_distance_m, "Pinhole distance; 0 = collimated")->capture_default_str();
  lens->add_option("--lamp-k", a->lamp_temperature_k, "Lamp colour temperature (blackbody)")->capture_default_str();
  lens->add_option("--wavelengths", a->wavelengths_per_channel, "Wavelength nodes per Bayer channel")->capture_default_str();
  lens->add_option("--platform-noise-deg", a->platform_noise_deg, "1-sigma joint noise")->capture_default_str();
  lens->add_option("--initial-iz-um", a->initial_iz_um, "Design focus I_z (start of the fit)")->capture_default_str();
  lens->add_option("--read-noise-e", a->read_noise_e, "Read noise (covariances)")->capture_default_str();
  lens->add_option("--window-half", a->window_half_px, "Fit window half-width, px")->capture_default_str();
  lens->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  return {lens, [a] { return RunCalibrateLens(*a); }};
}

}  // namespace starsim::app
