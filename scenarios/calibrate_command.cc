// `starsim calibrate detector`: the dark reference and the Healey–Kondepudy
// gain map of Dzamba (2009) chapter 3, from FITS frames or simulated.
//
//   starsim calibrate detector --darks DIR --flats DIR --frames-per-position 4 [-o DIR]
//   starsim calibrate detector --simulate [--scenario S] [--size 512] [--positions 56] ...
//
// Flats are grouped into card positions by the EXTRA card "card_position"
// when present, otherwise in name order, --frames-per-position at a time.
// Writes calibration.json (the Table 3.1 analog, storage, truth metrics for
// simulations) and calibration.bin (the compact form of section 3.5.1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "calib/dark_fpn.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "detector/fits_io.h"
#include "detector/frame_sources.h"
#include "scenarios/commands.h"
#include "scenarios/scenario.h"

namespace starsim::scenarios {
namespace {

namespace fs = std::filesystem;
using detector::Frame;

struct CalibrateArgs {
  std::string darks_dir, flats_dir, out_dir = "calibration", scenario_path;
  bool simulate = false;
  int frames_per_position = 4, positions = 56, darks = 100, size_px = 512, window_px = 19;
  double outlier_p = 3.0, exposure_s = 0.1, dark_step_dn = 0.5;
  int gain_bytes = 1;
};

std::vector<fs::path> FitsFiles(const std::string& dir, const char* what) {
  if (!fs::is_directory(dir)) throw InputError(dir, what, "not a directory", dir, "a directory of FITS frames");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".fits" || e.path().extension() == ".fit") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, what, "no FITS frames", "0", ">= 2 frames");
  return files;
}

// Rejects a "dark" whose mean rises far above its border or its bias (a lens
// cap left off), and a flat that saturates.
void CheckDark(const Frame& f, const fs::path& file) {
  double mean = 0;
  for (uint16_t v : f.dn.data) mean += v;
  mean /= static_cast<double>(f.dn.data.size());
  const double limit = f.meta.black_level_dn + 0.25 * (f.MaxDn() - f.meta.black_level_dn);
  if (mean > limit) {
    throw InputError(file.string(), "dark frame", "not dark: mean far above the black level", FormatValue(mean) + " DN",
                     "below " + FormatValue(limit) + " DN");
  }
}

void CheckFlat(const Frame& f, const fs::path& file) {
  int64_t saturated = 0;
  for (uint16_t v : f.dn.data) saturated += v >= f.MaxDn();
  if (saturated > static_cast<int64_t>(f.dn.data.size() / 1000)) {
    throw InputError(file.string(), "flat frame", "saturated pixels", std::to_string(saturated),
                     "<= 0.1% of the frame (lower the illumination or the exposure)");
  }
}

struct Truth {
  const detector::FixedPattern* pattern = nullptr;
  Image<float> dark_dn;
};

int Report(const calib::DarkReference& dark, const Image<float>& k_hat, const CalibrateArgs& a, const Truth* truth,
           const std::vector<Frame>& check_flats) {
  EnsureWritableDirectory(a.out_dir);
  nlohmann::json j;
  j["dark_frames"] = dark.frames;
  j["dark_exposure_s"] = dark.exposure_s;
  j["window_px"] = a.window_px;
  j["outlier_p"] = a.outlier_p;
  // Table 3.1 analog on an independent flat average.
  if (!check_flats.empty()) {
    Image<double> before(k_hat.width, k_hat.height, 0.0), after(k_hat.width, k_hat.height, 0.0);
    for (const Frame& f : check_flats) {
      const Image<float> c = calib::CorrectFrame(f, dark, k_hat);
      for (size_t i = 0; i < c.data.size(); ++i) {
        before.data[i] += (f.dn.data[i] - dark.dark_dn.data[i]) / check_flats.size();
        after.data[i] += c.data[i] / check_flats.size();
      }
    }
    const auto tb = calib::WindowedVariation(before, check_flats.front().meta, a.window_px);
    const auto ta = calib::WindowedVariation(after, check_flats.front().meta, a.window_px);
    std::printf("%-6s %28s %28s\n", "colour", "uncorrected: mean (sd) DN", "corrected: mean (sd) DN");
    for (size_t c = 0; c < tb.size(); ++c) {
      std::printf("%-6s %20.2f (%5.2f) %20.2f (%5.2f)\n", tb[c].channel.c_str(), tb[c].mean, tb[c].sd, ta[c].mean, ta[c].sd);
      j["window_variation"][tb[c].channel] = {{"uncorrected_mean_dn", tb[c].mean}, {"uncorrected_sd_dn", tb[c].sd},
                                              {"corrected_mean_dn", ta[c].mean}, {"corrected_sd_dn", ta[c].sd}};
    }
  }
  const calib::CompactCalibration compact = calib::Compact(dark, k_hat, a.dark_step_dn, a.gain_bytes);
  // Layout: dark codes (1 byte/pixel), gain codes (1 or 2 bytes/pixel,
  // little endian), then the exception list as (uint32 pixel, float32 DN).
  std::string blob;
  blob.append(reinterpret_cast<const char*>(compact.dark.data()), compact.dark.size());
  for (uint16_t g : compact.gain) {
    blob.push_back(static_cast<char>(g & 0xff));
    if (compact.gain_bytes == 2) blob.push_back(static_cast<char>(g >> 8));
  }
  for (const auto& [pixel, value] : compact.dark_exceptions) {
    blob.append(reinterpret_cast<const char*>(&pixel), sizeof pixel);
    blob.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  WriteTextAtomically(fs::path(a.out_dir) / "calibration.bin", blob);
  double q_dark = 0, q_gain = 0;
  for (size_t i = 0; i < compact.dark.size(); ++i) {
    q_dark += std::pow(compact.Dark(i) - dark.dark_dn.data[i], 2);
    q_gain += std::pow(compact.Gain(i) - k_hat.data[i], 2);
  }
  const double n = static_cast<double>(compact.dark.size());
  j["compact"] = {{"bytes_per_pixel", compact.BytesPerPixel()}, {"dark_base_dn", compact.dark_base_dn},
                  {"dark_step_dn", compact.dark_step_dn}, {"gain_bytes", compact.gain_bytes},
                  {"dark_quantisation_rms_dn", std::sqrt(q_dark / n)}, {"gain_quantisation_rms", std::sqrt(q_gain / n)},
                  {"dark_exception_pixels", compact.dark_exceptions.size()}, {"gain_clipped_pixels", compact.gain_clipped}};
  std::printf("compact calibration: %.3f bytes/pixel (%zu hot-pixel exceptions), quantisation adds %.3f DN (dark) and %.2e (gain) rms\n",
              compact.BytesPerPixel(), compact.dark_exceptions.size(), std::sqrt(q_dark / n), std::sqrt(q_gain / n));
  if (truth) {
    const int half = a.window_px / 2;
    double k2 = 0, d2 = 0;
    int64_t m = 0;
    for (int y = half; y < k_hat.height - half; ++y) {
      for (int x = half; x < k_hat.width - half; ++x) {
        const size_t i = static_cast<size_t>(y) * k_hat.width + x;
        k2 += std::pow(k_hat.data[i] - truth->pattern->prnu_gain.data[i], 2);
        d2 += std::pow(dark.dark_dn.data[i] - truth->dark_dn.data[i], 2);
        ++m;
      }
    }
    j["truth"] = {{"rms_k_hat_minus_k", std::sqrt(k2 / m)}, {"rms_dark_minus_truth_dn", std::sqrt(d2 / m)}};
    std::printf("against truth: RMS(K_hat - K) = %.5f, RMS(D_DC_hat - D_DC) = %.3f DN\n", std::sqrt(k2 / m), std::sqrt(d2 / m));
  }
  WriteTextAtomically(fs::path(a.out_dir) / "calibration.json", j.dump(2) + "\n");
  std::printf("starsim: detector calibration in %s\n", a.out_dir.c_str());
  return 0;
}

int RunSimulated(const CalibrateArgs& a) {
  const SkyScenario sc = a.scenario_path.empty() ? DefaultSkyScenario() : LoadSkyScenario(a.scenario_path);
  const detector::DetectorModel det(sc.detector);
  const int w = std::min(a.size_px, sc.camera.width_px), h = std::min(a.size_px, sc.camera.height_px);
  detector::ExposureRequest r;
  r.exposure_s = a.exposure_s;
  r.seed = sc.seed;
  r.sensor_width_px = sc.camera.width_px;
  r.sensor_height_px = sc.camera.height_px;
  r.origin_x_px = (sc.camera.width_px - w) / 2 & ~1;
  r.origin_y_px = (sc.camera.height_px - h) / 2 & ~1;
  calib::DarkReferenceBuilder darks;
  uint64_t frame = 0;
  for (int k = 0; k < a.darks; ++k) {
    r.frame = frame++;
    darks.Add(det.ExposeDark(w, h, r));
  }
  const calib::DarkReference dark = darks.Finish();
  calib::FpnEstimator fpn(dark, {a.window_px, a.outlier_p});
  for (int i = 0; i < a.positions; ++i) {
    // The card moves: its level and gradient change with each position.
    const double angle = 2 * M_PI * i / a.positions;
    detector::FlatIllumination card{sc.detector.full_well_e * (0.35 + 0.2 * std::sin(3 * angle)) / a.exposure_s,
                                    {0.8, 1.0, 0.6}, 0.3 * std::cos(angle), 0.3 * std::sin(angle), 0.0};
    std::vector<Frame> frames;
    for (int k = 0; k < a.frames_per_position; ++k) {
      r.frame = frame++;
      frames.push_back(detector::ExposeFlat(det, card, w, h, r));
    }
    fpn.AddConfiguration(frames);
    std::fprintf(stderr, "progress: card position %d/%d\n", i + 1, a.positions);
  }
  const Image<float> k_hat = fpn.Finish();
  // An independent uniform flat for the Table 3.1 analog.
  std::vector<Frame> check;
  const detector::FlatIllumination uniform{sc.detector.full_well_e * 0.4 / a.exposure_s, {0.8, 1.0, 0.6}, 0, 0, 0};
  for (int k = 0; k < 16; ++k) {
    r.frame = frame++;
    check.push_back(detector::ExposeFlat(det, uniform, w, h, r));
  }
  // Truth on the window.
  const auto& full = det.Pattern(sc.camera.width_px, sc.camera.height_px);
  detector::FixedPattern window;
  window.prnu_gain = Image<float>(w, h);
  for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) window.prnu_gain.at(x, y) = full.prnu_gain.at(x + r.origin_x_px, y + r.origin_y_px);
  Truth truth{&window, det.ExpectedElectrons(Image<float>(w, h, 0.0f), r)};
  for (float& v : truth.dark_dn.data) v = static_cast<float>(sc.detector.black_level_dn + sc.detector.SystemGainDnPerE() * v);
  return Report(dark, k_hat, a, &truth, check);
}

int RunFromFiles(const CalibrateArgs& a) {
  if (a.darks_dir.empty() || a.flats_dir.empty()) {
    throw InputError("command line", "--darks/--flats", "give both directories, or --simulate", "", "two directories of FITS frames");
  }
  calib::DarkReferenceBuilder darks;
  for (const auto& file : FitsFiles(a.darks_dir, "--darks")) {
    const Frame f = detector::ReadFits(file);
    CheckDark(f, file);
    darks.Add(f);
  }
  const calib::DarkReference dark = darks.Finish();
  calib::FpnEstimator fpn(dark, {a.window_px, a.outlier_p});
  // Group flats: by the card_position tag, else frames_per_position at a time.
  std::map<std::string, std::vector<fs::path>> groups;
  const auto files = FitsFiles(a.flats_dir, "--flats");
  for (size_t i = 0; i < files.size(); ++i) {
    const Frame head = detector::ReadFits(files[i]);
    const auto tag = head.meta.extra.find("card_position");
    char key[32];
    std::snprintf(key, sizeof key, "%08zu", i / static_cast<size_t>(a.frames_per_position));
    groups[tag != head.meta.extra.end() ? tag->second : key].push_back(files[i]);
  }
  for (const auto& [key, paths] : groups) {
    std::vector<Frame> frames;
    for (const auto& p : paths) {
      frames.push_back(detector::ReadFits(p));
      CheckFlat(frames.back(), p);
    }
    fpn.AddConfiguration(frames);  // streaming: one position in memory at a time
  }
  return Report(dark, fpn.Finish(), a, nullptr, {});
}

}  // namespace

Command AddCalibrateCommand(CLI::App& parent) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* calibrate = parent.add_subcommand("calibrate", "Calibrations of the thesis on frames (simulated or captured)");
  auto* det = calibrate->add_subcommand("detector", "Dark reference and Healey–Kondepudy gain map (thesis chapter 3)");
  calibrate->require_subcommand(1);
  det->add_option("--darks", a->darks_dir, "Directory of dark FITS frames (eq. 3.4)");
  det->add_option("--flats", a->flats_dir, "Directory of flat FITS frames of the moving card (eq. 3.5–3.13)");
  det->add_option("--frames-per-position", a->frames_per_position, "n2: frames per card position (untagged flats)")->capture_default_str();
  det->add_flag("--simulate", a->simulate, "Simulate the frames from the scenario's detector and compare with truth");
  det->add_option("--scenario", a->scenario_path, "With --simulate: scenario YAML (default: embedded)");
  det->add_option("--positions", a->positions, "With --simulate: n1 card positions")->capture_default_str();
  det->add_option("--dark-frames", a->darks, "With --simulate: n_dark")->capture_default_str();
  det->add_option("--size", a->size_px, "With --simulate: centred window size, px")->capture_default_str();
  det->add_option("--exposure-s", a->exposure_s, "With --simulate: exposure, s")->capture_default_str();
  det->add_option("--window", a->window_px, "W of eq. 3.8 (odd)")->capture_default_str();
  det->add_option("--outlier-p", a->outlier_p, "p of eq. 3.12")->capture_default_str();
  det->add_option("--dark-step-dn", a->dark_step_dn, "Compact storage: dark step, DN")->capture_default_str();
  det->add_option("--gain-bytes", a->gain_bytes, "Compact storage: bytes per pixel of K (1 or 2)")->capture_default_str();
  det->add_option("-o,--output", a->out_dir, "Output directory")->capture_default_str();
  return {calibrate, [a] {
            if (a->frames_per_position < 1) {
              throw InputError("command line", "--frames-per-position", "out of range", std::to_string(a->frames_per_position), ">= 1");
            }
            return a->simulate ? RunSimulated(*a) : RunFromFiles(*a);
          }};
}

}  // namespace starsim::scenarios
