#pragma once
// The subcommands over many runs: batch, merge, check, fit, tune. Each holds its --out folder
// for its whole life (one writer per folder) and stops cleanly on SIGINT or SIGTERM.

#include "tools/cli.hpp"

namespace tunnelsim::cli {

Subcommand addBatch(CLI::App& app);
Subcommand addMerge(CLI::App& app);
Subcommand addCheck(CLI::App& app);
Subcommand addFit(CLI::App& app);
Subcommand addTune(CLI::App& app);

}  // namespace tunnelsim::cli
