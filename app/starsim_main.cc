// The starsim command line.
//
//   starsim                       renders the embedded default scenario into ./out
//   starsim render [SCENARIO.yaml] [-o DIR] [--seed N] [--ra DEG --dec DEG --roll DEG] [--frames N]
//   starsim --help
//
// Bad input ends with one line "starsim: error: <file>: <key>: <problem> (got
// <value>; accepted: <range>)" and exit status 2; no partial files remain.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/errors.h"
#include "core/memory.h"
#include "app/commands.h"
#include "core/version.h"

using starsim::InputError;

int main(int argc, char** argv) {
  starsim::ReuseLargeAllocations();
  CLI::App app{"starsim " + std::string(starsim::kVersion) +
               ": physically based star-scene simulator for star trackers.\n"
               "With no command, renders the embedded default scenario (thesis camera, Orion) into ./out."};
  app.set_version_flag("--version", std::string(starsim::kVersion) + " (" + starsim::kGitDescribe + ")");
  const std::vector<starsim::app::Command> commands = starsim::app::AddAllCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error is bad
    // input, exit 2 like any other (CLI11's own codes are 105-114).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.run();
    }
    return commands.front().run();  // no command: render the default scenario
  } catch (const InputError& e) {
    std::fprintf(stderr, "starsim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "starsim: error: %s\n", e.what());
    return 1;
  }
}
