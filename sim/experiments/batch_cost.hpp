#pragma once
// What a batch will cost before it starts, from a sample of its runs' estimates
// (sim/run/run_cost.hpp), and whether that is within the limits.

#include <string>
#include <vector>

#include "sim/experiments/batch_spec.hpp"
#include "sim/run/run_cost.hpp"

namespace tunnelsim::sim {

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
std::string exceedsLimits(const BatchCost& cost, const RunLimits& limits);

}  // namespace tunnelsim::sim
