// The subcommands of `starsim` (scenarios/commands.h).
//
// Each command lives in its own file and registers itself on the top-level
// CLI11 app, returning the function that runs it once parsing succeeded.
// The run function may throw InputError (exit 2) or another exception (exit 1).
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace starsim::app {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddRenderCommand(CLI::App& parent);  // render_command.cc
Command AddLabCommand(CLI::App& parent);     // lab_command.cc (`starsim lab render`)
Command AddStudyCommand(CLI::App& parent);   // study_command.cc (`starsim study centroid|detection`)
Command AddPsfMapCommand(CLI::App& parent);  // psf_map_command.cc (`starsim psf-map`)
std::vector<Command> AddDetectorCommands(CLI::App& parent);  // detector_commands.cc (`frames`, `ptc`)
Command AddCalibrateCommand(CLI::App& parent);  // calibrate_command.cc (`calibrate detector`)
Command AddRunCommand(CLI::App& parent);        // run_command.cc (`run SCENARIO`, any kind)
Command AddMergeCommand(CLI::App& parent);      // run_command.cc (`merge SHARD_DIRS`)
Command AddDatasetCommand(CLI::App& parent);    // run_command.cc (`dataset SCENARIO`)
Command AddCaptureCommand(CLI::App& parent);    // capture_command.cc (`capture`, V4L2 and raw import)
Command AddCentroidCommand(CLI::App& parent);   // centroid_command.cc (`centroid --frames DIR`)
Command AddSolveCommand(CLI::App& parent);      // solve_command.cc (`solve --frames DIR`)
Command AddStarIdCommand(CLI::App& parent);     // solve_command.cc (`star-id database`)

// Every command, the default (render) first.
inline std::vector<Command> AddAllCommands(CLI::App& parent) {
  std::vector<Command> commands;
  commands.push_back(AddRenderCommand(parent));
  commands.push_back(AddLabCommand(parent));
  commands.push_back(AddStudyCommand(parent));
  commands.push_back(AddPsfMapCommand(parent));
  for (Command& c : AddDetectorCommands(parent)) commands.push_back(std::move(c));
  commands.push_back(AddCalibrateCommand(parent));
  commands.push_back(AddRunCommand(parent));
  commands.push_back(AddMergeCommand(parent));
  commands.push_back(AddDatasetCommand(parent));
  commands.push_back(AddCaptureCommand(parent));
  commands.push_back(AddCentroidCommand(parent));
  commands.push_back(AddSolveCommand(parent));
  commands.push_back(AddStarIdCommand(parent));
  return commands;
}

}  // namespace starsim::app
