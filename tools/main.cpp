// tunnelsim: the command line. Thin: parses arguments, calls the libraries, prints, and turns
// errors into messages and exit codes (2 = bad input, 1 = failure while running, 128 + signal
// when stopped). Each subcommand is one function (tools/run_commands, tools/experiment_commands).

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <vector>

#include "tools/commands.hpp"

int main(int argc, char** argv) {
  using namespace tunnelsim::cli;
  // llvmpipe rasterises in the calling thread: for the sensor's 64² view its worker threads'
  // hand-offs cost more than they share (a 10 m run: 5.5–6.8 s wall with them, 4.3 s without).
  // Batches use the cores by running scenarios side by side instead. The user's value wins.
  ::setenv("LP_NUM_THREADS", "0", 0);
  CLI::App app{"TunnelSim: optical-flow distance measurement in dark tunnels, simulated"};
  app.require_subcommand(1);
  std::vector<Subcommand> subcommands = addRunCommands(app);
  for (Subcommand& s : addExperimentCommands(app)) subcommands.push_back(s);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  try {
    for (const Subcommand& s : subcommands)
      if (*s.app) return s.run();
  } catch (const std::exception& e) {
    return reportError(e);
  }
  return 0;
}
