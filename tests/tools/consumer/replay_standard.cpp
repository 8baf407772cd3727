// Reads a module's log with the installed log reader and prints each built-in estimator's
// distance as `tunnelsim replay` does: the same code, linked from the package.
#include <cstdio>
#include <exception>

#include "estimator/estimators.hpp"
#include "estimator/sensor_log.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: replay_standard log.csv\n");
    return 2;
  }
  try {
    using namespace tunnelsim::estimator;
    const SensorLog log = readLogFile(argv[1]);
    for (const auto& [name, track] : runEstimators(EstimatorsOptions{}, log)) {
      std::printf("  %-31s %8.3f m\n", name.c_str(), track.distance_m.empty() ? 0.0 : track.distance_m.back());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay_standard: %s\n", e.what());
    return 1;
  }
  return 0;
}
