#pragma once
// The subcommands, one function each (tools/run_commands.cpp: run, render, config, replay, scene,
// flight-options, bench; tools/experiment_commands.cpp: batch, merge, check, fit, tune, each of
// which holds its --out folder for its whole life and stops cleanly on SIGINT or SIGTERM).

#include <vector>

#include "tools/cli.hpp"

namespace tunnelsim::cli {

/// The subcommands about one run, added to `app`.
std::vector<Subcommand> addRunCommands(CLI::App& app);
/// The subcommands over many runs, added to `app`.
std::vector<Subcommand> addExperimentCommands(CLI::App& app);

}  // namespace tunnelsim::cli
