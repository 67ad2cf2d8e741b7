// `starsim lab render`: frames of the projector–screen–sensor lab rig with
// their truth (docs/lab.md).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "core/errors.h"
#include "scenarios/commands.h"
#include "scenarios/lab_scenario.h"

namespace starsim::scenarios {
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
  const bool tty = ::isatty(STDERR_FILENO);
  const auto summary = RunLabScenario(sc, a.out_dir, [&](int done, int total) {
    if (tty) {
      std::fprintf(stderr, "\rlab: %d/%d frames", done, total);
      if (done == total) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "progress: %d/%d frames\n", done, total);
    }
  });
  std::printf("starsim: wrote %d lab frame(s) of %s to %s in %.2f s\n", summary.frames_written, sc.source_name.c_str(),
              a.out_dir.c_str(), summary.seconds);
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
  return {lab, [args] { return RunLabRender(*args); }};
}

}  // namespace starsim::scenarios
