#include "sim/experiments/batch_cost.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tunnelsim::sim {

BatchCost estimateBatch(const BatchSpec& spec, const std::vector<BatchRun>& runs, int jobs, int samples) {
  BatchCost cost;
  cost.runs = static_cast<int64_t>(runs.size());
  if (runs.empty()) return cost;
  const size_t n = std::min<size_t>(runs.size(), size_t(std::max(samples, 1)));
  RunCost sum;
  for (size_t k = 0; k < n; ++k) {
    const BatchRun& run = runs[k * runs.size() / n];
    try {
      const RunCost r = estimateRun(loadRunConfig(spec, run));
      sum.frames += r.frames;
      sum.readouts += r.readouts;
      sum.seconds += r.seconds;
      sum.memory_bytes = std::max(sum.memory_bytes, r.memory_bytes);
    } catch (const std::exception&) {
      // a run that does not load will fail at once
    }
  }
  const double scale = double(runs.size()) / n;
  cost.total = {static_cast<int64_t>(sum.frames * scale), static_cast<int64_t>(sum.readouts * scale),
                sum.memory_bytes, sum.seconds * scale};
  cost.seconds_on_jobs = cost.total.seconds / std::max(jobs, 1);
  return cost;
}

std::string exceedsLimits(const BatchCost& c, const RunLimits& l) {
  if (c.runs > l.max_runs) {
    return fmt::format("the batch has {} runs, more than {}: split it (--shard K/N on several machines) or "
                       "pass --no-limits", c.runs, l.max_runs);
  }
  if (c.total.memory_bytes > l.max_memory_bytes) {
    return fmt::format("a run of the batch would need {} of memory (estimated), more than {}: shorter runs, or "
                       "--no-limits", humanBytes(c.total.memory_bytes), humanBytes(l.max_memory_bytes));
  }
  if (c.seconds_on_jobs > l.max_seconds) {
    return fmt::format("the batch would take {} runs, {} (estimated), {} on its workers: longer than {}. "
                       "Fewer or shorter runs, --shard K/N over machines, or --no-limits",
                       c.runs, describe(c.total), humanDuration(c.seconds_on_jobs), humanDuration(l.max_seconds));
  }
  return "";
}

}  // namespace tunnelsim::sim
