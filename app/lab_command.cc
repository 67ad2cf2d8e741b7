// `starsim lab render`: frames of the projector–screen–sensor lab rig with
// their truth (docs/lab.md); `starsim lab calibrate`: the thesis's lab
// calibration on that rig or on captured frames (docs/lab_calibration.md).

#include <array>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <memory>
#include <optional>
#include <string>

#include "core/errors.h"
#include "core/progress.h"
#include "core/units.h"
#include "app/commands.h"
#include "scenarios/lab_calibrate.h"
#include "scenarios/lab_scenario.h"

namespace starsim::app {

using namespace scenarios;  // NOLINT: the command layer speaks the scenario and study types
namespace {

struct LabRenderArgs {
  std::string scenario_path;
  std::string out_dir = "out_lab";
  std::optional<long long> seed;
  std::optional<int> frames, threads, samples_per_pixel;
};

int RunLabRender(const LabRenderArgs& a) {
  LabScenario sc = a.scenario_path.empty() ? DefaultLabScenario() : LoadLabScenario(a.scenario_path);
  std::string note;
  if (a.seed) {
    if (*a.seed < 0) throw InputError("command line", "--seed", "out of range", std::to_string(*a.seed), "[0, 2^63)");
    sc.seed = static_cast<uint64_t>(*a.seed);
    note += " seed=" + std::to_string(*a.seed);
  }
  if (a.frames) {
    if (*a.frames < 1) throw InputError("command line", "--frames", "out of range", std::to_string(*a.frames), "[1, 1000000]");
    sc.frames = *a.frames;
    note += " frames=" + std::to_string(*a.frames);
  }
  if (a.samples_per_pixel) {
    const int n = *a.samples_per_pixel;
    int k = 1;
    while (k * k < n) ++k;
    if (n < 1 || n > 1024 || k * k != n) {
      throw InputError("command line", "--spp", "must be a perfect square", std::to_string(n), "1, 4, 9, 16, ..., 1024");
    }
    sc.samples_per_pixel = n;
    note += " samples_per_pixel=" + std::to_string(n);
  }
  if (a.threads) {
    if (*a.threads < 0) throw InputError("command line", "--threads", "out of range", std::to_string(*a.threads), "[0, 1024]");
    sc.threads = *a.threads;  // never changes the output, so not part of the hash
  }
  if (!note.empty()) sc.canonical_text += "\n# command-line overrides:" + note + "\n";
  const auto summary = RunLabScenario(sc, a.out_dir, MakeStageProgressFor("lab frames"));
  std::printf("starsim: wrote %d lab frame(s) of %s to %s in %.2f s\n", summary.frames_written, sc.source_name.c_str(),
              a.out_dir.c_str(), summary.seconds);
  return 0;
}

struct LabCalibrateArgs {
  std::string scenario_path;
  std::string out_dir = "out_lab_calibration";
  std::string grids = "8x6,12x9,16x12,20x15";
  bool one_per_frame = false, no_extended = false, write_frames = false;
  std::string frames_dir;
  int mock_steps = 100, multistarts = 4;
  std::optional<long long> seed;
  std::optional<int> threads;
};

std::vector<std::array<int, 2>> ParseGrids(const std::string& text) {
  std::vector<std::array<int, 2>> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    int c = 0, r = 0;
    char x = 0, extra = 0;
    if (std::sscanf(item.c_str(), "%d%c%d%c", &c, &x, &r, &extra) != 3 || x != 'x' || c < 2 || r < 2 || c > 200 || r > 200) {
      throw InputError("command line", "--grids", "not a list of COLUMNSxROWS grids", text, "e.g. 8x6,12x9,16x12,20x15 (2..200 each)");
    }
    out.push_back({c, r});
    pos = comma + 1;
  }
  return out;
}

int RunLabCalibrate(const LabCalibrateArgs& a) {
  LabScenario sc = a.scenario_path.empty() ? DefaultLabScenario() : LoadLabScenario(a.scenario_path);
  if (a.seed) {
    if (*a.seed < 0) throw InputError("command line", "--seed", "out of range", std::to_string(*a.seed), "[0, 2^63)");
    sc.seed = static_cast<uint64_t>(*a.seed);
    sc.canonical_text += "\n# command-line overrides: seed=" + std::to_string(*a.seed) + "\n";
  }
  LabCalibrateOptions o;
  o.grids = ParseGrids(a.grids);
  o.matching = a.one_per_frame ? LabMatching::kOnePerFrame : LabMatching::kBinaryCoded;
  o.extended = !a.no_extended;
  if (a.mock_steps < 0 || a.mock_steps > 100000) {
    throw InputError("command line", "--mock-steps", "out of range", std::to_string(a.mock_steps), "[0, 100000]");
  }
  if (a.multistarts < 0 || a.multistarts > 1000) {
    throw InputError("command line", "--multistarts", "out of range", std::to_string(a.multistarts), "[0, 1000]");
  }
  o.mock_steps = a.frames_dir.empty() ? a.mock_steps : 0;  // mock patterns need the live rig
  o.multistarts = a.multistarts;
  o.frames_dir = a.frames_dir;
  o.write_frames = a.write_frames;
  if (a.threads) {
    if (*a.threads < 0) throw InputError("command line", "--threads", "out of range", std::to_string(*a.threads), "[0, 1024]");
    o.threads = *a.threads;
  }
  if (!a.frames_dir.empty() && !std::filesystem::is_directory(a.frames_dir)) {
    throw InputError("command line", "--frames", "not a directory", a.frames_dir, "a folder of captured grid frames");
  }
  const auto s = RunLabCalibration(sc, o, a.out_dir, [](const std::string& line) { std::fprintf(stderr, "lab calibrate: %s\n", line.c_str()); });
  const auto& g = s.thesis.back();
  std::printf("starsim: lab calibration of %s: %d frames, grid %dx%d thesis-14 rms %.4f px, mean residual %.5f deg",
              sc.source_name.c_str(), s.frames_imaged, g.columns, g.rows, g.fit.rms_px, DegFromRad(g.fit.mean_angle_rad));
  if (g.has_truth) std::printf(", mean placement %.6f deg", DegFromRad(g.placement_mean_rad));
  if (!s.extended.empty() && s.extended.back().has_truth) {
    std::printf("; extended-17 mean placement %.6f deg", DegFromRad(s.extended.back().placement_mean_rad));
  }
  if (s.mock.steps > 0) {
    std::printf("; mock arc %.5f deg, dihedral %.5f deg (means)", DegFromRad(s.mock.measured.arc_mean_rad),
                DegFromRad(s.mock.measured.dihedral_mean_rad));
  }
  std::printf("; wrote %s in %.1f s\n", a.out_dir.c_str(), s.seconds);
  return 0;
}

}  // namespace

Command AddLabCommand(CLI::App& parent) {
  auto args = std::make_shared<LabRenderArgs>();
  auto* lab = parent.add_subcommand("lab", "The projector-screen-sensor lab (thesis chapter 2), ray-traced with Embree");
  lab->require_subcommand(1);
  auto* render = lab->add_subcommand("render", "Render frames of a lab rig scenario (YAML, docs/lab.md) with their truth");
  render->add_option("scenario", args->scenario_path, "Rig scenario YAML (default: the embedded default_lab.yaml)");
  render->add_option("-o,--output", args->out_dir, "Output directory (created if missing)")->capture_default_str();
  render->add_option("--seed", args->seed, "Override the scenario seed (integer >= 0)");
  render->add_option("--frames", args->frames, "Render at most this many frames of the pattern");
  render->add_option("--spp", args->samples_per_pixel, "Override samples per pixel (a perfect square)");
  render->add_option("--threads", args->threads, "Worker threads (0 = all cores); never changes the output");
  auto cargs = std::make_shared<LabCalibrateArgs>();
  auto* cal = lab->add_subcommand("calibrate",
                                  "Calibrate the lab rig (thesis sections 2.3-2.4): image grids, centroid, fit the "
                                  "14-parameter model (and the extended one), test mock star patterns (docs/lab_calibration.md)");
  cal->add_option("scenario", cargs->scenario_path, "Rig scenario YAML (default: the embedded default_lab.yaml)");
  cal->add_option("-o,--output", cargs->out_dir, "Output directory (created if missing)")->capture_default_str();
  cal->add_option("--grids", cargs->grids, "Grids to calibrate with, COLUMNSxROWS, comma separated (Table 2.2)")->capture_default_str();
  cal->add_flag("--one-per-frame", cargs->one_per_frame, "One point per frame, as the thesis (default: binary-coded frames)");
  cal->add_flag("--no-extended", cargs->no_extended, "Fit only the thesis's 14-parameter model");
  cal->add_option("--mock-steps", cargs->mock_steps, "Rotations of the mock triangle (section 2.4.2; 0 = none)")->capture_default_str();
  cal->add_option("--multistarts", cargs->multistarts, "Extra fit starts around the coarse guess")->capture_default_str();
  cal->add_option("--frames", cargs->frames_dir, "Read captured grid frames (FITS, named grid_CxR_NNN.fits) from this folder instead of rendering");
  cal->add_flag("--write-frames", cargs->write_frames, "Write the rendered grid frames to <output>/frames");
  cal->add_option("--seed", cargs->seed, "Override the scenario seed (integer >= 0)");
  cal->add_option("--threads", cargs->threads, "Worker threads (0 = all cores); never changes the output");
  return {lab, [args, cargs, render, cal] {
            if (cal->parsed()) return RunLabCalibrate(*cargs);
            (void)render;
            return RunLabRender(*args);
          }};
}

}  // namespace starsim::app
