#include "estimator/external.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include "estimator/plugin_abi.h"
#include "estimator/sensor_log.hpp"

extern char** environ;

namespace tunnelsim::estimator {

std::string externalGreeting(const std::string& name) {
  return fmt::format("tunnelsim-estimator {} {}", kExternalProtocolVersion, name);
}

namespace {

using Clock = std::chrono::steady_clock;

/// What both kinds share: the readouts answered so far and what they answered besides the
/// distance. The first answer fixes how many fields every answer gives.
class AnsweringEstimator : public ExternalEstimator {
 public:
  explicit AnsweringEstimator(std::string name) : name_(std::move(name)) {}
  const ExternalAnswers& answers() const override { return answers_; }

 protected:
  /// "estimator 'x', readout N (t_us T)" for the readout being answered: built for messages only.
  std::string where(int64_t t_us) const {
    return fmt::format("estimator '{}', readout {} (t_us {})", name_, count_ + 1, t_us);
  }
  /// Keeps one answer of `given` values and returns its distance.
  Real answered(const Real* values, int given, int64_t t_us) {
    if (fields_ == 0) fields_ = given;
    if (given != fields_) {
      throw ExternalEstimatorError(fmt::format("{}: answered {} value(s), the first answer {}: every answer gives the "
                                               "same fields", where(t_us), given, fields_));
    }
    if (fields_ >= 2) answers_.speed_mps.push_back(values[1]);
    if (fields_ >= 3) answers_.variance_m2.push_back(values[2]);
    ++count_;
    return values[0];
  }

  std::string name_;

 private:
  size_t count_ = 0;
  int fields_ = 0;
  ExternalAnswers answers_;
};

/// One answer line: the distance, optionally a speed and a variance, separated by commas or
/// blanks, each a finite number. Returns how many it holds.
int parseAnswer(const std::string& line, Real* values, const std::string& where) {
  int n = 0;
  const char* p = line.c_str();
  auto skipSeparators = [&] { while (*p == ' ' || *p == '\t' || *p == ',' || *p == '\r') ++p; };
  skipSeparators();
  while (*p != '\0') {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    const bool separated = end != p && (*end == '\0' || *end == ' ' || *end == '\t' || *end == ',' || *end == '\r');
    if (!separated || n == 3 || !std::isfinite(v) || errno == ERANGE) {
      throw ExternalEstimatorError(fmt::format("{}: expected 'distance_m [speed_mps [variance_m2]]', finite "
                                               "numbers, got '{}'", where, line.substr(0, 120)));
    }
    values[n++] = static_cast<Real>(v);
    p = end;
    skipSeparators();
  }
  if (n == 0) throw ExternalEstimatorError(fmt::format("{}: expected 'distance_m [speed_mps [variance_m2]]', got an empty line", where));
  return n;
}

/// A program spoken to over a socket pair (its standard input and output) and read on its
/// standard error. A socket, unlike a pipe, lets a write to a program that died fail with EPIPE
/// instead of raising SIGPIPE in the harness.
class PipeEstimator final : public AnsweringEstimator {
 public:
  PipeEstimator(std::string name, ExternalEstimatorOptions options)
      : AnsweringEstimator(std::move(name)), options_(std::move(options)) {
    start();
    std::string header = externalGreeting(name_) + "\n";
    for (const auto& [key, value] : options_.options) header += fmt::format("option {} {}\n", key, value);
    header += fmt::format("columns {}\n", fmt::join(logColumns(), ","));
    send(header, "its header");
  }
  ~PipeEstimator() override { stop(); }

  Real update(const Readout& r) override {
    const std::string where = this->where(r.t_us);
    send(logRow(r) + "\n", where);
    const std::string line = receiveLine(where);
    Real values[3] = {0, 0, 0};
    return answered(values, parseAnswer(line, values, where), r.t_us);
  }

  void finish() override {
    ::shutdown(socket_, SHUT_WR);  // end of the readouts: the program sees end of input
    const int status = waitExit(Clock::now() + timeout());
    if (status < 0) {
      stop();
      throw ExternalEstimatorError(fmt::format("estimator '{}': did not exit within {} s of its last readout{}",
                                               name_, options_.timeout_s, stderrTail()));
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw ExternalEstimatorError(fmt::format("estimator '{}': {} after its last readout{}", name_,
                                               exitText(status), stderrTail()));
    }
  }


 private:
  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(static_cast<int64_t>(std::ceil(options_.timeout_s * 1000)));
  }

  void start() {
    if (options_.command.empty()) throw ExternalEstimatorError(fmt::format("estimator '{}': no command", name_));
    int pair[2], err[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) fail("cannot make its socket pair");
    if (::pipe2(err, O_CLOEXEC) != 0) {
      ::close(pair[0]), ::close(pair[1]);
      fail("cannot make its stderr pipe");
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pair[1], 0);
    posix_spawn_file_actions_adddup2(&actions, pair[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err[1], 2);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // none of the harness's files leak into it
    if (!options_.working_dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, options_.working_dir.c_str());
    std::vector<char*> argv;
    for (const std::string& a : options_.command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int spawned = ::posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(pair[1]), ::close(err[1]);
    socket_ = pair[0], stderr_ = err[0];
    if (spawned != 0) {
      pid_ = -1;
      throw ExternalEstimatorError(fmt::format("estimator '{}': cannot start '{}' in '{}': {}", name_,
                                               options_.command[0], options_.working_dir, std::strerror(spawned)));
    }
    // posix_spawnp reports a program it could not run (not found, not executable) as exit 127.
  }

  [[noreturn]] void fail(const char* what) {
    throw ExternalEstimatorError(fmt::format("estimator '{}': {}: {}", name_, what, std::strerror(errno)));
  }

  void send(const std::string& text, const std::string& where) {
    size_t sent = 0;
    while (sent < text.size()) {
      const ssize_t n = ::send(socket_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw ExternalEstimatorError(fmt::format("{}: cannot send it the readout: {}", where, endedText()));
      sent += static_cast<size_t>(n);
    }
  }

  /// The next line of its output; its stderr is drained meanwhile, so it cannot block on it.
  std::string receiveLine(const std::string& where) {
    const auto deadline = Clock::now() + timeout();
    for (;;) {
      const size_t newline = output_.find('\n');
      if (newline != std::string::npos) {
        std::string line = output_.substr(0, newline);
        output_.erase(0, newline + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) {
        stop();
        throw ExternalEstimatorError(fmt::format("{}: no answer within {} s (it was stopped){}", where,
                                                 options_.timeout_s, stderrTail()));
      }
      pollfd fds[2] = {{socket_, POLLIN, 0}, {stderr_, POLLIN, 0}};
      if (::poll(fds, stderr_ >= 0 ? 2 : 1, static_cast<int>(left)) < 0 && errno != EINTR) fail("poll");
      if (stderr_ >= 0 && fds[1].revents) drainStderr();
      if (fds[0].revents) {
        char buffer[4096];
        const ssize_t n = ::recv(socket_, buffer, sizeof buffer, 0);
        if (n == 0 || (n < 0 && errno != EINTR)) {
          throw ExternalEstimatorError(fmt::format("{}: it closed its output before answering: {}", where, endedText()));
        }
        if (n > 0) output_.append(buffer, static_cast<size_t>(n));
        if (output_.size() > (1u << 20)) {
          throw ExternalEstimatorError(fmt::format("{}: more than 1 MiB without a newline", where));
        }
      }
    }
  }

  void drainStderr() {
    char buffer[4096];
    const ssize_t n = ::read(stderr_, buffer, sizeof buffer);
    if (n <= 0) {
      ::close(stderr_);
      stderr_ = -1;
      return;
    }
    errors_.append(buffer, static_cast<size_t>(n));
    if (errors_.size() > 4000) errors_.erase(0, errors_.size() - 2000);
  }

  /// "; its stderr ends: ..." (the last few hundred bytes it wrote there), or "".
  std::string stderrTail() {
    while (stderr_ >= 0) {
      pollfd fd{stderr_, POLLIN, 0};
      if (::poll(&fd, 1, 0) <= 0) break;
      drainStderr();
    }
    std::string tail = errors_.size() > 400 ? "..." + errors_.substr(errors_.size() - 400) : errors_;
    while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r')) tail.pop_back();
    return tail.empty() ? "" : "; its stderr ends: " + tail;
  }

  /// Why it no longer listens: how it exited (waited for briefly), and its stderr.
  std::string endedText() {
    const int status = waitExit(Clock::now() + std::chrono::milliseconds(std::min<int64_t>(timeout().count(), 2000)));
    return (status < 0 ? std::string("it is still running") : exitText(status)) + stderrTail();
  }

  static std::string exitText(int status) {
    if (WIFSIGNALED(status)) return fmt::format("it was killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
    if (WEXITSTATUS(status) == 127) return "it exited with status 127 (the program could not be run)";
    return fmt::format("it exited with status {}", WEXITSTATUS(status));
  }

  /// Its exit status once it exits before `deadline` (-1 if it does not), reaped.
  int waitExit(Clock::time_point deadline) {
    if (pid_ < 0) return status_;
    for (;;) {
      int status = 0;
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) {
        pid_ = -1, status_ = status;
        return status;
      }
      if (done < 0 && errno != EINTR) return -1;
      if (Clock::now() >= deadline) return -1;
      if (stderr_ >= 0) {
        pollfd fd{stderr_, POLLIN, 0};
        if (::poll(&fd, 1, 5) > 0) drainStderr();
      } else {
        ::usleep(2000);
      }
    }
  }

  void stop() {
    if (pid_ >= 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      pid_ = -1, status_ = status;
    }
    if (socket_ >= 0) ::close(socket_), socket_ = -1;
    if (stderr_ >= 0) ::close(stderr_), stderr_ = -1;
  }

  ExternalEstimatorOptions options_;
  pid_t pid_ = -1;
  int status_ = -1;
  int socket_ = -1, stderr_ = -1;
  std::string output_, errors_;
};

/// A loaded plug-in library's functions; the library stays loaded while any estimator uses it.
struct PluginLibrary {
  std::shared_ptr<void> handle;
  decltype(&tunnelsim_estimator_create) create = nullptr;
  decltype(&tunnelsim_estimator_update) update = nullptr;
  decltype(&tunnelsim_estimator_finish) finish = nullptr;
  decltype(&tunnelsim_estimator_destroy) destroy = nullptr;
};

template <class F>
F symbol(void* handle, const char* name, const std::string& estimator, const std::string& path) {
  void* s = ::dlsym(handle, name);
  if (!s) throw ExternalEstimatorError(fmt::format("estimator '{}': plug-in '{}' exports no {}", estimator, path, name));
  return reinterpret_cast<F>(s);
}

PluginLibrary openPlugin(const std::string& name, const std::string& path) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ExternalEstimatorError(fmt::format("estimator '{}': cannot load plug-in: {}", name, ::dlerror()));
  PluginLibrary lib;
  lib.handle = std::shared_ptr<void>(handle, [](void* h) { ::dlclose(h); });
  const int version = symbol<decltype(&tunnelsim_estimator_abi_version)>(handle, "tunnelsim_estimator_abi_version", name, path)();
  if (version != kExternalProtocolVersion) {
    throw ExternalEstimatorError(fmt::format("estimator '{}': plug-in '{}' speaks ABI {}, this harness {}", name, path,
                                             version, kExternalProtocolVersion));
  }
  lib.create = symbol<decltype(lib.create)>(handle, "tunnelsim_estimator_create", name, path);
  lib.update = symbol<decltype(lib.update)>(handle, "tunnelsim_estimator_update", name, path);
  lib.finish = symbol<decltype(lib.finish)>(handle, "tunnelsim_estimator_finish", name, path);
  lib.destroy = symbol<decltype(lib.destroy)>(handle, "tunnelsim_estimator_destroy", name, path);
  return lib;
}

/// A library once loaded stays loaded until the process ends, so that a tune's thousands of
/// evaluations do not each load it again from disk.
PluginLibrary loadPlugin(const std::string& name, const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, PluginLibrary> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(path); it != loaded.end()) return it->second;
  PluginLibrary lib = openPlugin(name, path);
  loaded[path] = lib;
  return lib;
}

/// The plug-in's path, a relative one read from the working folder.
std::string pluginPath(const ExternalEstimatorOptions& o) {
  if (o.plugin.front() == '/' || o.working_dir.empty()) return o.plugin;
  return o.working_dir + "/" + o.plugin;
}

tunnelsim_readout abiReadout(const Readout& r) {
  return {r.t_us, r.frame_count_since_last_readout, r.pixel_flow_x_integral_rad, r.pixel_flow_y_integral_rad,
          r.gyro_x_rate_integral_rad, r.gyro_y_rate_integral_rad, r.gyro_z_rate_integral_rad,
          r.integration_timespan_us, r.sonar_timestamp_us, r.ground_distance_m, r.gyro_temperature_degc,
          r.quality, r.range_raw_cm, r.imu_samples, r.imu_dv_x_mps, r.imu_dv_y_mps, r.imu_dv_z_mps};
}

class PluginEstimator final : public AnsweringEstimator {
 public:
  PluginEstimator(std::string name, const ExternalEstimatorOptions& options)
      : AnsweringEstimator(std::move(name)), lib_(loadPlugin(name_, pluginPath(options))) {
    std::vector<tunnelsim_option> list;
    for (const auto& [key, value] : options.options) list.push_back({key.c_str(), value.c_str()});
    char error[512] = "";
    state_ = lib_.create(list.data(), static_cast<int32_t>(list.size()), error, sizeof error);
    if (!state_) throw ExternalEstimatorError(fmt::format("estimator '{}': create failed: {}", name_, terminated(error)));
  }
  ~PluginEstimator() override {
    if (state_) lib_.destroy(state_);
  }

  Real update(const Readout& r) override {
    const tunnelsim_readout readout = abiReadout(r);
    tunnelsim_estimate e{0, 0, 0, 0};
    char error[512];
    error[0] = '\0';
    if (lib_.update(state_, &readout, &e, error, sizeof error) != 0) {
      throw ExternalEstimatorError(fmt::format("{}: {}", where(r.t_us), terminated(error)));
    }
    const Real values[3] = {static_cast<Real>(e.distance_m), static_cast<Real>(e.speed_mps), static_cast<Real>(e.variance_m2)};
    if (e.fields < 1 || e.fields > 3) throw ExternalEstimatorError(fmt::format("{}: fields {}, expected 1 to 3", where(r.t_us), e.fields));
    for (int i = 0; i < e.fields; ++i) {
      if (!std::isfinite(values[i])) throw ExternalEstimatorError(fmt::format("{}: answered {}, expected a finite number", where(r.t_us), values[i]));
    }
    return answered(values, e.fields, r.t_us);
  }

  void finish() override {
    char error[512] = "";
    if (lib_.finish(state_, error, sizeof error) != 0) {
      throw ExternalEstimatorError(fmt::format("estimator '{}': finish failed: {}", name_, terminated(error)));
    }
  }


 private:
  static std::string terminated(char* error) {
    error[511] = '\0';
    return error[0] ? error : "(no message)";
  }

  PluginLibrary lib_;
  void* state_ = nullptr;
};

}  // namespace

std::unique_ptr<ExternalEstimator> makeExternalEstimator(const std::string& name, const ExternalEstimatorOptions& options) {
  if (!options.plugin.empty()) return std::make_unique<PluginEstimator>(name, options);
  return std::make_unique<PipeEstimator>(name, options);
}

}  // namespace tunnelsim::estimator
