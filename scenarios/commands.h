// The subcommands of `starsim` (scenarios/commands.h).
//
// Each command lives in its own file and registers itself on the top-level
// CLI11 app, returning the function that runs it once parsing succeeded.
// The run function may throw InputError (exit 2) or another exception (exit 1).
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace starsim::scenarios {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddRenderCommand(CLI::App& parent);  // render_command.cc

// Every command, the default (render) first.
inline std::vector<Command> AddAllCommands(CLI::App& parent) {
  std::vector<Command> commands;
  commands.push_back(AddRenderCommand(parent));
  return commands;
}

}  // namespace starsim::scenarios
