#pragma once
// The CLI's helper scripts (plots) started as programs with an argument vector: no shell in
// between, so a folder's name is only ever a name.

#include <atomic>
#include <string>
#include <vector>

namespace tunnelsim::cli {

/// How a helper ended.
struct HelperExit {
  enum Kind { Exited, Signalled, Stopped, NotStarted } kind = Exited;
  int code = 0;       ///< Exited: its exit code; Signalled: the signal; NotStarted: errno
  std::string text() const;
};

/// Runs `argv` (argv[0] a path) and waits for it; when `stop` is set meanwhile it is sent
/// SIGTERM (then SIGKILL after a second) and the result is Stopped.
HelperExit runHelper(const std::vector<std::string>& argv, const std::atomic<bool>* stop = nullptr);

/// A file the project ships (tools/plot_run, configs/dtss_flight.yaml, ...): where an installed
/// tunnelsim keeps it (<prefix>/share/tunnelsim/, found from the running program's own path), or
/// else in the source tree this program was built from.
std::string projectFile(const std::string& relative);

/// One of the project's Python helpers (tools/NAME) on Debian's interpreter, which has
/// python3-matplotlib: "" when it ran, else a warning for a dependency that is missing; throws
/// OutputError (exit 3: it could not write) or std::runtime_error (it failed or was killed).
std::string runPlotHelper(const std::string& name, const std::vector<std::string>& args,
                          const std::atomic<bool>* stop);

}  // namespace tunnelsim::cli
