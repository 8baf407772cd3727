#include "sim/run/run_cost.hpp"

#include "sim/run/scenario.hpp"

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

}  // namespace

std::string humanBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (bytes >= 1000 && u < 4) bytes /= 1000, ++u;
  return fmt::format("{:.0f} {}", bytes, units[u]);
}

std::string humanDuration(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  if (s < 172800) return fmt::format("{:.1f} h", s / 3600);
  return fmt::format("{:.0f} days", s / 86400);
}

RunCost estimateRun(const ScenarioConfig& c) {
  RunCost cost;
  cost.frames = Scenario::nominalFrames(c);
  const CameraOptions cam = flowCamera(c.module);
  const double duration_s = cost.frames / cam.frame_rate_hz;
  cost.readouts = static_cast<int64_t>(duration_s * c.module.readout_rate_hz);
  const double side = double(cam.window_px) / cam.binning * cam.render_samples_per_binned_px;
  const double samples = side * side;
  // Four float RGBA targets and their read-backs, the blur's buffers.
  cost.memory_bytes = cost.readouts * kRowBytes + samples * 16 * 8;
  cost.seconds = cost.frames * (kFrameSeconds + kSampleSeconds * samples);
  return cost;
}

std::string describe(const RunCost& c) {
  return fmt::format("{} frames, {} readouts, {} of memory, ~{} on one core", c.frames, c.readouts,
                     humanBytes(c.memory_bytes), humanDuration(c.seconds));
}

std::string exceedsLimits(const RunCost& c, const RunLimits& l) {
  std::vector<std::string> why;
  if (c.memory_bytes > l.max_memory_bytes) why.push_back(fmt::format("more memory than {}", humanBytes(l.max_memory_bytes)));
  if (c.seconds > l.max_seconds) why.push_back(fmt::format("longer than {}", humanDuration(l.max_seconds)));
  if (why.empty()) return "";
  return fmt::format("the run would take {} (estimated): {}. Shorten trajectory.distance_m, lower "
                     "module.camera.frame_rate_hz or module.readout_rate_hz, or a smaller "
                     "module.camera.window_px; --no-limits runs it anyway",
                     describe(c), fmt::join(why, " and "));
}

}  // namespace tunnelsim::sim
