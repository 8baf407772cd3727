#pragma once
// What a run or a batch will cost before it starts: frames, readouts, memory and time, so that
// a config that is valid but absurd (10 km at 1000 Hz, a 752 px window, a million seeds) is
// refused up front with the numbers, instead of filling the machine's memory or its week.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/harness/batch.hpp"
#include "sim/harness/scenario.hpp"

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

struct BatchCost {
  int64_t runs = 0;
  RunCost total;          ///< summed over the runs (memory: the largest run's)
  double seconds_on_jobs = 0;  ///< total seconds over `jobs` workers
};
/// From up to `samples` runs spread over the matrix, scaled to all of them (a batch of a million
/// runs is estimated without loading a million configs). Runs whose config does not load count
/// as nothing: they will be recorded as failed.
BatchCost estimateBatch(const BatchSpec& spec, const std::vector<BatchRun>& runs, int jobs, int samples = 200);

/// "" when within the limits, else why not, with the estimate and what to change.
std::string exceedsLimits(const RunCost& cost, const RunLimits& limits);
std::string exceedsLimits(const BatchCost& cost, const RunLimits& limits);
/// One line: "12,345 frames, 1,234 readouts, 12 MB, ~3 min".
std::string describe(const RunCost& cost);

}  // namespace tunnelsim::sim
