#pragma once
// What a run or a batch will cost before it starts: frames, readouts, memory and time, so that
// a config that is valid but absurd (10 km at 1000 Hz, a 752 px window, a million seeds) is
// refused up front with the numbers, instead of filling the machine's memory or its week.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/config/scenario_config.hpp"

namespace tunnelsim::sim {

struct RunCost {
  int64_t frames = 0;     ///< camera frames at the nominal rate
  int64_t readouts = 0;   ///< log rows
  double memory_bytes = 0;  ///< the run's peak: the log, truth and tracks in memory and as text, the render targets
  double seconds = 0;     ///< on one core of a 2020s desktop CPU (llvmpipe), from a per-pixel and per-frame cost
};

struct RunLimits {
  double max_memory_bytes = 8e9;                 ///< a run's own peak
  double max_seconds = 24 * 3600.0;              ///< a run, or a batch on its workers
  int64_t max_runs = 100000;                     ///< a batch's runs
};

RunCost estimateRun(const ScenarioConfig& config);

/// "" when within the limits, else why not, with the estimate and what to change.
std::string exceedsLimits(const RunCost& cost, const RunLimits& limits);
/// One line: "12,345 frames, 1,234 readouts, 12 MB, ~3 min".
std::string describe(const RunCost& cost);
/// "526 kB", "13 GB".
std::string humanBytes(double bytes);
/// "45 s", "3 min", "2.5 h", "4 days".
std::string humanDuration(double seconds);

}  // namespace tunnelsim::sim
