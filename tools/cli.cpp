#include "tools/cli.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>

#include "estimator/sensor_log.hpp"
#include "render/scene.hpp"
#include "sim/config/binder.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/experiments/folder_lock.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void onStopSignal(int signal) {
  if (g_signal == 0) g_signal = signal;
  g_stop = true;
}

}  // namespace

const std::atomic<bool>* stopOnSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
  return &g_stop;
}

int stopSignal() { return g_signal; }
int stoppedExitCode() { return 128 + g_signal; }

std::string signalName(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : fmt::format("signal {}", signal);
}

int workerCount(int jobs) { return jobs > 0 ? jobs : int(std::max(1u, std::thread::hardware_concurrency())); }

std::string outOrDefault(const std::string& out, const std::string& file) {
  namespace fs = std::filesystem;
  return out.empty() ? (fs::path("out") / fs::path(file).stem()).string() : out;
}

sim::ScenarioConfig loadConfig(const std::string& path, std::optional<uint64_t> seed) {
  sim::ScenarioConfig config = sim::loadScenario(path);
  if (seed) config.seed = *seed;
  return config;
}

std::string scoreLine(const std::string& name, const estimator::Score& s) {
  return fmt::format("  {:<31} {:8.3f} m  error {:+7.3f} m ({:+6.2f} %)  rmse {:.3f} m\n", name, s.distance_m,
                     s.error_m, s.error_pct, s.rmse_m);
}

int reportError(const std::exception& e) {
  if (const auto* config = dynamic_cast<const sim::ConfigError*>(&e)) {
    for (const sim::ConfigIssue& issue : config->issues()) std::cerr << "error: " << issue.text() << "\n";
    return kBadInput;
  }
  std::cerr << "error: " << e.what() << "\n";
  const bool bad_input = dynamic_cast<const UsageError*>(&e) || dynamic_cast<const estimator::LogError*>(&e) ||
                         dynamic_cast<const render::SceneError*>(&e) || dynamic_cast<const sim::ScenarioError*>(&e) ||
                         dynamic_cast<const sim::FolderBusy*>(&e);
  return bad_input ? kBadInput : 1;
}

}  // namespace tunnelsim::cli
