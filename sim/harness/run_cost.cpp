#include "sim/harness/run_cost.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>


namespace tunnelsim::sim {
namespace {

// Measured on this project's reference machine (run's per-frame figures, single-thread
// llvmpipe): a lit frame costs about 0.3 ms besides its shading, plus 50 ns per rendered
// sample; a dark frame's exposure stretches it, which only lowers the frame count.
constexpr double kFrameSeconds = 0.3e-3;
constexpr double kSampleSeconds = 50e-9;
// A log row in memory (Readout, TruthSample, a track point per estimator) and as CSV text.
constexpr double kRowBytes = 96 + 72 + 3 * 16 + 3 * 140;

std::string human(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (bytes >= 1000 && u < 4) bytes /= 1000, ++u;
  return fmt::format("{:.0f} {}", bytes, units[u]);
}

std::string duration(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  if (s < 172800) return fmt::format("{:.1f} h", s / 3600);
  return fmt::format("{:.0f} days", s / 86400);
}

}  // namespace

RunCost estimateRun(const ScenarioConfig& c) {
  RunCost cost;
  cost.frames = Scenario::nominalFrames(c);
  const double duration_s = cost.frames / c.module.camera.frame_rate_hz;
  cost.readouts = static_cast<int64_t>(duration_s * c.module.readout_rate_hz);
  const CameraOptions& cam = c.module.camera;
  const double side = double(cam.window_px) / cam.binning * cam.render_samples_per_binned_px;
  const double samples = side * side;
  // Four float RGBA targets and their read-backs, the blur's buffers.
  cost.memory_bytes = cost.readouts * kRowBytes + samples * 16 * 8;
  cost.seconds = cost.frames * (kFrameSeconds + kSampleSeconds * samples);
  return cost;
}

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

std::string describe(const RunCost& c) {
  return fmt::format("{} frames, {} readouts, {} of memory, ~{} on one core", c.frames, c.readouts,
                     human(c.memory_bytes), duration(c.seconds));
}

std::string exceedsLimits(const RunCost& c, const RunLimits& l) {
  std::vector<std::string> why;
  if (c.memory_bytes > l.max_memory_bytes) why.push_back(fmt::format("more memory than {}", human(l.max_memory_bytes)));
  if (c.seconds > l.max_seconds) why.push_back(fmt::format("longer than {}", duration(l.max_seconds)));
  if (why.empty()) return "";
  return fmt::format("the run would take {} (estimated): {}. Shorten trajectory.distance_m, lower "
                     "module.camera.frame_rate_hz or module.readout_rate_hz, or a smaller "
                     "module.camera.window_px; --no-limits runs it anyway",
                     describe(c), fmt::join(why, " and "));
}

std::string exceedsLimits(const BatchCost& c, const RunLimits& l) {
  if (c.runs > l.max_runs) {
    return fmt::format("the batch has {} runs, more than {}: split it (--shard K/N on several machines) or "
                       "pass --no-limits", c.runs, l.max_runs);
  }
  if (c.total.memory_bytes > l.max_memory_bytes) {
    return fmt::format("a run of the batch would need {} of memory (estimated), more than {}: shorter runs, or "
                       "--no-limits", human(c.total.memory_bytes), human(l.max_memory_bytes));
  }
  if (c.seconds_on_jobs > l.max_seconds) {
    return fmt::format("the batch would take {} runs, {} (estimated), {} on its workers: longer than {}. "
                       "Fewer or shorter runs, --shard K/N over machines, or --no-limits",
                       c.runs, describe(c.total), duration(c.seconds_on_jobs), duration(l.max_seconds));
  }
  return "";
}

}  // namespace tunnelsim::sim
