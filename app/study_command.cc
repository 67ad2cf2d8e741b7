// `starsim study centroid|detection`: accuracy studies against truth
// (scenarios/centroid_study.h, docs/centroiding.md).

#include <cstdio>
#include <memory>
#include <string>

#include "calib/centroid.h"
#include "core/errors.h"
#include "core/progress.h"
#include "studies/centroid_study.h"
#include "app/commands.h"
#include "scenarios/scenario.h"

namespace starsim::app {

using namespace scenarios;  // NOLINT: the command layer speaks the scenario and study types
using namespace studies;  // NOLINT
namespace {

struct StudyArgs {
  std::string scenario_path;
  std::string bayer = "per-channel";
  CentroidStudyOptions centroid;
  DetectionStudyOptions detection;
  long long seed = -1;
};

SkyScenario LoadScenario(const StudyArgs& a) {
  SkyScenario sc = a.scenario_path.empty() ? DefaultSkyScenario() : LoadSkyScenario(a.scenario_path);
  if (a.seed >= 0) sc.seed = static_cast<uint64_t>(a.seed);
  return sc;
}

Progress MakeProgress() { return MakeStageProgress(); }  // core/progress.h

}  // namespace

Command AddStudyCommand(CLI::App& parent) {
  auto args = std::make_shared<StudyArgs>();
  auto* study = parent.add_subcommand("study", "Accuracy studies against truth (centroid, detection)");
  study->require_subcommand(1);
  auto* centroid = study->add_subcommand("centroid",
      "Sweep magnitude (SNR), sub-pixel phase and defocus; CSV + PNG of bias (S-curve) and RMS vs the Cramer-Rao bound");
  centroid->add_option("scenario", args->scenario_path, "Scenario YAML for camera, detector, exposure (default: embedded)");
  centroid->add_option("-o,--output", args->centroid.out_dir, "Output directory")->capture_default_str();
  centroid->add_option("--trials", args->centroid.trials, "Noise realisations per point [2, 1e6]")->capture_default_str();
  centroid->add_option("--defocus-um", args->centroid.defocus_um, "Defocus values, um [0, 500]")->delimiter(',')->capture_default_str();
  centroid->add_option("--v-mag", args->centroid.v_mag, "Star V magnitudes for the SNR sweep")->delimiter(',')->capture_default_str();
  centroid->add_option("--scurve-v-mag", args->centroid.scurve_v_mag, "V magnitude of the S-curve star")->capture_default_str();
  centroid->add_option("--bayer", args->bayer, "Bayer handling: per-channel, green, bin2x2")->capture_default_str();
  centroid->add_option("--threads", args->centroid.threads, "Worker threads (0 = all); never changes the output");
  centroid->add_option("--seed", args->seed, "Override the scenario seed");
  auto* detection = study->add_subcommand("detection",
      "Render frames of the scenario; detection completeness vs SNR, false detections, centroid/CRB, attitude NEES");
  detection->add_option("scenario", args->scenario_path, "Scenario YAML (default: embedded)");
  detection->add_option("-o,--output", args->detection.out_dir, "Output directory")->capture_default_str();
  detection->add_option("--frames", args->detection.frames, "Frames to render [1, 100000]")->capture_default_str();
  detection->add_option("--snr-min", args->detection.snr_min, "Completeness threshold on the matched-filter SNR")->capture_default_str();
  detection->add_option("--k-sigma", args->detection.detection.k_sigma, "Detection threshold, sigma of the smoothed noise")->capture_default_str();
  detection->add_option("--min-area", args->detection.detection.min_area_px, "Smallest component, 2x2 bins above threshold")->capture_default_str();
  detection->add_option("--seed", args->seed, "Override the scenario seed");
  auto run = [args, centroid, detection]() {
    if (centroid->parsed()) {
      const auto mode = calib::ParseBayerMode(args->bayer);
      if (!mode) throw InputError("command line", "--bayer", "unknown Bayer handling", args->bayer, "per-channel, green, bin2x2");
      args->centroid.bayer = *mode;
      RunCentroidStudy(LoadScenario(*args), args->centroid, MakeProgress());
      std::printf("starsim: centroid study written to %s\n", args->centroid.out_dir.c_str());
    } else if (detection->parsed()) {
      RunDetectionStudy(LoadScenario(*args), args->detection, MakeProgress());
      std::printf("starsim: detection study written to %s\n", args->detection.out_dir.c_str());
    }
    return 0;
  };
  return {study, run};
}

}  // namespace starsim::app
