// `starsim calibrate detector`: the dark reference and the Healey–Kondepudy
// gain map of Dzamba (2009) chapter 3, from FITS frames or simulated.
//
//   starsim calibrate detector --darks DIR --flats DIR --frames-per-position 4 [-o DIR]
//   starsim calibrate detector --simulate [--scenario S] [--size 512] [--positions 56] ...
//
// Flats are grouped into card positions by the EXTRA card "card_position"
// when present, otherwise in name order, --frames-per-position at a time.
// Frames stream: one card position is in memory at a time. Writes
// calibration.json, calibration.bin (section 3.5.1), fig_3_3.png and, with
// --simulate, the truth metrics and the Table 3.1 analog
// (scenarios/detector_calibration.h).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "calib/dark_fpn.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/progress.h"
#include "detector/fits_io.h"
#include "app/commands.h"
#include "scenarios/detector_calibration.h"

namespace starsim::app {

using namespace scenarios;  // NOLINT: the command layer speaks the scenario and study types
namespace {

namespace fs = std::filesystem;
using detector::Frame;

struct CalibrateArgs {
  std::string darks_dir, flats_dir, out_dir = "calibration", scenario_path;
  bool simulate = false;
  int frames_per_position = 4;
  std::optional<int> positions, darks, size_px, window_px, gain_bytes;
  std::optional<double> outlier_p, dark_step_dn;
  bool sigma_clip = false;
};

std::vector<fs::path> FitsFiles(const std::string& dir, const char* what) {
  if (!fs::is_directory(dir)) throw InputError(dir, what, "not a directory", dir, "a directory of FITS frames");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".fits" || e.path().extension() == ".fit") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.size() < 2) throw InputError(dir, what, "too few FITS frames", std::to_string(files.size()), ">= 2 frames");
  return files;
}

// Rejects a "dark" whose mean rises far above its black level (a lens cap
// left off).
void CheckDark(const Frame& f, const fs::path& file) {
  double mean = 0;
  for (uint16_t v : f.dn.data) mean += v;
  mean /= static_cast<double>(f.dn.data.size());
  const double limit = f.meta.black_level_dn + 0.25 * (f.SaturationDn() - f.meta.black_level_dn);
  if (mean > limit) {
    throw InputError(file.string(), "dark frame", "not dark: mean far above the black level", FormatValue(mean) + " DN",
                     "below " + FormatValue(limit) + " DN (cap the lens, darken the room)");
  }
}

// Every frame must match the first dark in size, window, Bayer phase and
// bit depth; the flats also in exposure (the library checks it too, but
// here the message can name the file).
void CheckLike(const Frame& f, const Frame& first, const fs::path& file, bool same_exposure) {
  auto shape = [](const Frame& x) {
    return std::to_string(x.width()) + "x" + std::to_string(x.height()) + " at (" + std::to_string(x.meta.origin_x_px) + ", " +
           std::to_string(x.meta.origin_y_px) + "), " + std::string(detector::BayerPatternName(x.meta.bayer)) + ", " +
           std::to_string(x.meta.adc_bits) + " bit";
  };
  if (shape(f) != shape(first)) throw InputError(file.string(), "frame", "differs from the first dark frame", shape(f), shape(first));
  if (same_exposure && std::fabs(f.meta.exposure_s - first.meta.exposure_s) > 1e-9 * std::max(1.0, first.meta.exposure_s)) {
    throw InputError(file.string(), "EXPTIME", "exposure differs from the darks'", FormatValue(f.meta.exposure_s) + " s",
                     FormatValue(first.meta.exposure_s) + " s (take darks at the flats' exposure)");
  }
}

int RunFromFiles(const CalibrateArgs& a) {
  if (a.darks_dir.empty() || a.flats_dir.empty()) {
    throw InputError("command line", "--darks/--flats", "give both directories, or --simulate", "", "two directories of FITS frames");
  }
  const auto start = std::chrono::steady_clock::now();
  calib::DarkReferenceBuilder darks({a.sigma_clip, 3.0});
  std::optional<Frame> first;
  for (const auto& file : FitsFiles(a.darks_dir, "--darks")) {
    Frame f = detector::ReadFits(file);
    if (!first) first = f;
    CheckLike(f, *first, file, true);
    CheckDark(f, file);
    darks.Add(f);
  }
  const calib::DarkReference dark = darks.Finish();
  calib::FpnOptions options;
  options.window_px = a.window_px.value_or(options.window_px);
  options.outlier_p = a.outlier_p.value_or(options.outlier_p);
  calib::FpnEstimator fpn(dark, options);
  // Group flats: by the card_position tag, else frames_per_position at a time.
  std::map<std::string, std::vector<fs::path>> groups;
  const auto files = FitsFiles(a.flats_dir, "--flats");
  for (size_t i = 0; i < files.size(); ++i) {
    const Frame head = detector::ReadFits(files[i]);
    CheckLike(head, *first, files[i], true);
    const auto tag = head.meta.extra.find("card_position");
    char key[32];
    std::snprintf(key, sizeof key, "%010zu", i / static_cast<size_t>(a.frames_per_position));
    std::string group = key;
    if (tag != head.meta.extra.end()) {
      // Numeric tags in numeric order (the sums then run as in the simulation).
      const bool numeric = !tag->second.empty() && tag->second.size() <= 10 &&
                           tag->second.find_first_not_of("0123456789") == std::string::npos;
      group = numeric ? std::string(10 - tag->second.size(), '0') + tag->second : "~" + tag->second;
    }
    groups[group].push_back(files[i]);
  }
  for (const auto& [key, paths] : groups) {
    std::vector<Frame> frames;
    for (const auto& p : paths) frames.push_back(detector::ReadFits(p));
    try {
      fpn.AddConfiguration(frames);  // streaming: one position in memory at a time
    } catch (const InputError& e) {
      throw InputError(paths.front().parent_path().string(), "card position " + key, e.what());
    }
  }
  const Image<float> k_hat = fpn.Finish();
  EnsureWritableDirectory(a.out_dir);
  nlohmann::json j;
  j["dark_frames"] = dark.frames;
  j["positions"] = fpn.configurations();
  j["window_px"] = options.window_px;
  j["outlier_p"] = options.outlier_p;
  j["dark_exposure_s"] = dark.exposure_s;
  WriteCalibrationProducts(dark, k_hat, fpn.CheckIllumination(k_hat), a.dark_step_dn.value_or(0.5), a.gain_bytes.value_or(1),
                           a.out_dir, &j);
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteTextAtomically(fs::path(a.out_dir) / "calibration.json", j.dump(2) + "\n");
  std::printf("starsim: detector calibration from %d darks and %d card positions in %s (%.2f s)\n", dark.frames,
              fpn.configurations(), a.out_dir.c_str(), j["seconds"].get<double>());
  return 0;
}

int RunSimulated(const CalibrateArgs& a) {
  DetectorCalibrationScenario sc =
      a.scenario_path.empty() ? DefaultDetectorCalibrationScenario() : LoadDetectorCalibrationScenario(a.scenario_path);
  sc.positions = a.positions.value_or(sc.positions);
  sc.frames_per_position = a.frames_per_position;
  sc.dark_frames = a.darks.value_or(sc.dark_frames);
  sc.fpn.window_px = a.window_px.value_or(sc.fpn.window_px);
  sc.fpn.outlier_p = a.outlier_p.value_or(sc.fpn.outlier_p);
  sc.dark_step_dn = a.dark_step_dn.value_or(sc.dark_step_dn);
  sc.gain_bytes = a.gain_bytes.value_or(sc.gain_bytes);
  sc.sigma_clip = sc.sigma_clip || a.sigma_clip;
  if (a.size_px) {
    const auto& cam = sc.sky.camera;
    const int w = std::min(*a.size_px, cam.width_px), h = std::min(*a.size_px, cam.height_px);
    sc.sky.window = {(cam.width_px - w) / 2 & ~1, (cam.height_px - h) / 2 & ~1, w, h};
  }
  sc.star_frames = 0;  // the faint-star study and the sweep belong to `starsim run`
  sc.sweep.enabled = false;
  RunDetectorCalibration(sc, a.out_dir, MakeStageProgress());
  std::printf("starsim: detector calibration in %s\n", a.out_dir.c_str());
  return 0;
}

void CheckArgs(const CalibrateArgs& a) {
  auto range = [](const char* key, std::optional<int> v, int lo, int hi) {
    if (v && (*v < lo || *v > hi)) throw InputError("command line", key, "out of range", std::to_string(*v), "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  range("--frames-per-position", a.frames_per_position, 1, 10000);
  range("--positions", a.positions, 2, 10000);
  range("--dark-frames", a.darks, 2, 100000);
  range("--size", a.size_px, 16, 65536);
  range("--gain-bytes", a.gain_bytes, 1, 2);
  if (a.window_px && (*a.window_px < 3 || *a.window_px > 1001 || *a.window_px % 2 == 0)) {
    throw InputError("command line", "--window", "must be odd", std::to_string(*a.window_px), "odd in [3, 1001]");
  }
}

}  // namespace

Command AddCalibrateLensCommand(CLI::App* calibrate);  // calibrate_lens.cc (`calibrate lens`)

Command AddCalibrateCommand(CLI::App& parent) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* calibrate = parent.add_subcommand("calibrate", "Calibrations of the thesis on frames (simulated or captured)");
  auto* det = calibrate->add_subcommand("detector", "Dark reference and Healey-Kondepudy gain map (thesis chapter 3)");
  calibrate->require_subcommand(1);
  det->add_option("--darks", a->darks_dir, "Directory of dark FITS frames (eq. 3.4), at the flats' exposure");
  det->add_option("--flats", a->flats_dir, "Directory of flat FITS frames of the moving card (eq. 3.5-3.13)");
  det->add_option("--frames-per-position", a->frames_per_position, "n2: frames per card position (untagged flats)")->capture_default_str();
  det->add_flag("--simulate", a->simulate, "Simulate the frames (detector-calibration scenario) and compare with truth");
  det->add_option("--scenario", a->scenario_path, "With --simulate: detector-calibration scenario YAML (default: embedded)");
  det->add_option("--positions", a->positions, "With --simulate: n1 card positions");
  det->add_option("--dark-frames", a->darks, "With --simulate: n_dark");
  det->add_option("--size", a->size_px, "With --simulate: a centred square window of this size, px");
  det->add_option("--window", a->window_px, "W of eq. 3.8 (odd, default 19)");
  det->add_option("--outlier-p", a->outlier_p, "p of eq. 3.12 (default 3)");
  det->add_flag("--sigma-clip", a->sigma_clip, "Sigma-clipped mean of the darks");
  det->add_option("--dark-step-dn", a->dark_step_dn, "Compact storage: dark step, DN (default 0.5)");
  det->add_option("--gain-bytes", a->gain_bytes, "Compact storage: bytes per pixel of K (1 or 2)");
  det->add_option("-o,--output", a->out_dir, "Output directory")->capture_default_str();
  return {calibrate, [a, lens = AddCalibrateLensCommand(calibrate)] {
            if (lens.app->parsed()) return lens.run();
            CheckArgs(*a);
            return a->simulate ? RunSimulated(*a) : RunFromFiles(*a);
          }};
}

}  // namespace starsim::app
