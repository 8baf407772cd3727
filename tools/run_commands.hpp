#pragma once
// The subcommands about one run: run, render, config, replay, scene export, flight-options, bench.

#include "tools/cli.hpp"

namespace tunnelsim::cli {

Subcommand addRun(CLI::App& app);
Subcommand addRender(CLI::App& app);
Subcommand addConfig(CLI::App& app);
Subcommand addReplay(CLI::App& app);
Subcommand addScene(CLI::App& app);
Subcommand addFlightOptions(CLI::App& app);
Subcommand addBench(CLI::App& app);

}  // namespace tunnelsim::cli
