#pragma once
// What the subcommands share: how bad input and stops end (exit codes), signals, defaults.
// The CLI is the only place that prints or exits; the libraries throw.

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "estimator/score.hpp"
#include "sim/config/scenario_config.hpp"

namespace tunnelsim::cli {

constexpr int kBadInput = 2;

/// Bad input the user can fix: reported without a stack of context, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A subcommand: its parser, and what runs when it is the one given (returns the exit code).
struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

/// SIGINT and SIGTERM set the flag that stops batches between frames (and the helpers they run).
const std::atomic<bool>* stopOnSignals();
/// The signal that stopped the command (0: none).
int stopSignal();
/// The exit code of a stopped command: 128 + the signal (130 for SIGINT, 143 for SIGTERM).
int stoppedExitCode();
/// "SIGINT", "SIGTERM".
std::string signalName(int signal);

/// --jobs, or all cores when not given.
int workerCount(int jobs);
/// --out, or out/<the file's name without its extension>.
std::string outOrDefault(const std::string& out, const std::string& file);

/// A scenario file loaded, with its seed replaced when one is given.
sim::ScenarioConfig loadConfig(const std::string& path, std::optional<uint64_t> seed);
/// "  standard   12.345 m  error +0.123 m (+1.00 %)  rmse 0.100 m".
std::string scoreLine(const std::string& name, const estimator::Score& s);

/// Prints an error; returns 2 for input the user can fix, 1 for a failure while running.
int reportError(const std::exception& e);

}  // namespace tunnelsim::cli
