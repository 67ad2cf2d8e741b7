// `starsim run SCENARIO`: runs any scenario file by its kind (top-level
// `kind:`): sky (the default), detector-calibration, or a lab rig (a file
// with a `projector:` section).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "scenarios/yaml_section.h"
#include "scenarios/commands.h"
#include "scenarios/detector_calibration.h"
#include "scenarios/lab_scenario.h"
#include "scenarios/run_sky.h"

namespace starsim::scenarios {
namespace {

struct RunArgs {
  std::string path, out_dir = "out";
  std::optional<int> threads;
};

// One progress line: a bar on a terminal, plain lines in logs.
void Progress(const std::string& stage, int done, int total) {
  if (::isatty(STDERR_FILENO)) {
    const int width = 30, filled = total > 0 ? width * done / total : width;
    std::fprintf(stderr, "\r%-16s [%s%s] %d/%d", stage.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total);
    if (done == total) std::fputc('\n', stderr);
  } else if (done == total || done % 10 == 0) {
    std::fprintf(stderr, "progress: %s %d/%d\n", stage.c_str(), done, total);
  }
}

std::string Kind(const std::string& path, const std::string& text) {
  const YAML::Node root = LoadScenarioYaml(text, path);
  if (!root.IsMap()) throw InputError(path, "<top>", "a scenario must be a mapping", "", "a YAML mapping with a kind");
  if (root["kind"]) return root["kind"].as<std::string>();
  return root["projector"] ? "lab" : "sky";
}

int Run(const RunArgs& a) {
  const std::string text = ReadFileToString(a.path);
  const std::string kind = Kind(a.path, text);
  if (a.threads && *a.threads < 0) throw InputError("command line", "--threads", "out of range", std::to_string(*a.threads), "[0, 1024]");
  if (kind == "detector-calibration") {
    DetectorCalibrationScenario sc = ParseDetectorCalibrationScenario(text, a.path);
    if (a.threads) sc.threads = sc.sky.threads = *a.threads;
    RunDetectorCalibration(sc, a.out_dir, Progress);
    std::printf("starsim: detector calibration of %s in %s\n", a.path.c_str(), a.out_dir.c_str());
  } else if (kind == "lab") {
    LabScenario sc = LoadLabScenario(a.path);
    if (a.threads) sc.threads = *a.threads;
    const auto s = RunLabScenario(sc, a.out_dir, [](int done, int total) { Progress("lab frames", done, total); });
    std::printf("starsim: wrote %d lab frame(s) of %s to %s in %.2f s\n", s.frames_written, a.path.c_str(), a.out_dir.c_str(), s.seconds);
  } else if (kind == "sky") {
    SkyScenario sc = ParseSkyScenario(text, a.path);
    if (a.threads) sc.threads = *a.threads;
    const auto s = RunSkyScenario(sc, a.out_dir, [](int done, int total) { Progress("frames", done, total); });
    std::printf("starsim: wrote %d frame(s) of %s to %s in %.2f s\n", s.frames_written, a.path.c_str(), a.out_dir.c_str(), s.seconds);
  } else {
    throw InputError(a.path, "kind", "unknown scenario kind", kind, "sky, detector-calibration (or a lab rig file)");
  }
  return 0;
}

}  // namespace

Command AddRunCommand(CLI::App& parent) {
  auto a = std::make_shared<RunArgs>();
  auto* run = parent.add_subcommand("run", "Run a scenario file of any kind: sky, detector-calibration, or a lab rig");
  run->add_option("scenario", a->path, "Scenario YAML (its kind: decides what runs)")->required();
  run->add_option("-o,--output", a->out_dir, "Output directory (created if missing)")->capture_default_str();
  run->add_option("--threads", a->threads, "Worker threads (0 = all cores); never changes the output");
  return {run, [a] { return Run(*a); }};
}

}  // namespace starsim::scenarios
