#include "tools/helper_process.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "sim/run/run_output.hpp"

extern char** environ;

namespace tunnelsim::cli {

std::string HelperExit::text() const {
  switch (kind) {
    case Exited: return fmt::format("exit {}", code);
    case Signalled: return fmt::format("killed by signal {} ({})", code, strsignal(code));
    case Stopped: return "stopped";
    case NotStarted: return fmt::format("could not start: {}", std::strerror(code));
  }
  return "";
}

HelperExit runHelper(const std::vector<std::string>& argv, const std::atomic<bool>* stop) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child starts with the default dispositions and mask, whatever this process set.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, args[0], nullptr, &attributes, args.data(), environ);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) return {HelperExit::NotStarted, error};
  bool stopping = false;
  auto stop_sent = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (stopping) return {HelperExit::Stopped, 0};
      if (WIFSIGNALED(status)) return {HelperExit::Signalled, WTERMSIG(status)};
      return {HelperExit::Exited, WEXITSTATUS(status)};
    }
    if (r < 0 && errno != EINTR) return {HelperExit::NotStarted, errno};
    if (stop && stop->load() && !stopping) {
      ::kill(pid, SIGTERM);
      stopping = true;
      stop_sent = std::chrono::steady_clock::now();
    }
    if (stopping && std::chrono::steady_clock::now() - stop_sent > std::chrono::seconds(1)) ::kill(pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string projectFile(const std::string& relative) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = self.parent_path().parent_path() / "share" / "tunnelsim" / relative;
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return (std::filesystem::path(TUNNELSIM_SOURCE_DIR) / relative).string();
}

std::string runPlotHelper(const std::string& name, const std::vector<std::string>& args,
                          const std::atomic<bool>* stop) {
  constexpr const char* kPython = "/usr/bin/python3";  // Debian's: python3-matplotlib is its
  const std::string script = projectFile("tools/" + name);
  std::vector<std::string> argv{kPython, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const HelperExit done = runHelper(argv, stop);
  if (done.kind == HelperExit::Stopped) return "";
  if (done.kind == HelperExit::NotStarted) {
    return fmt::format("plots skipped: {} {} (Debian's python3 with python3-matplotlib draws them)", kPython,
                       done.text());
  }
  if (done.kind == HelperExit::Exited && done.code == 0) return "";
  if (done.kind == HelperExit::Exited && done.code == 4) {
    return fmt::format("plots skipped: tools/{} needs python3-matplotlib (tools/bootstrap installs it)", name);
  }
  if (done.kind == HelperExit::Exited && done.code == 3) {
    throw sim::OutputError(fmt::format("tools/{}: cannot write its plots (it said why above)", name));
  }
  throw std::runtime_error(fmt::format("tools/{} failed ({}); everything else is written", name, done.text()));
}

}  // namespace tunnelsim::cli
