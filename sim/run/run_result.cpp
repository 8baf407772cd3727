#include "sim/run/run_result.hpp"

#include <cmath>

namespace tunnelsim::sim {

void scoreRun(const estimator::EstimatorsOptions& estimators, RunResult& result) {
  estimator::ReferenceTrack reference;
  for (const TruthSample& s : result.truth) {
    reference.t_us.push_back(s.t_us);
    reference.distance_m.push_back(s.distance_m);
  }
  std::vector<estimator::SensorLog> extra;
  for (const SensorResult& s : result.extra_sensors) extra.push_back(s.log);
  result.tracks = estimator::runEstimators(estimators, result.log, extra);
  for (const auto& [name, track] : result.tracks) {
    result.scores[name] = estimator::score(track, reference);
  }
}

FlowStats summariseFlow(const estimator::SensorLog& log, int64_t valid_frames, int64_t frames) {
  FlowStats stats;
  double quality_sum = 0, rotation = 0, flow = 0;
  int valid_readouts = 0;
  for (const estimator::Readout& r : log) {
    quality_sum += r.quality;
    valid_readouts += r.quality > 0;  // a PX4Flow's mean quality is 0 only when no frame was valid
    rotation += std::hypot(r.gyro_x_rate_integral_rad, r.gyro_y_rate_integral_rad);
    flow += std::hypot(r.pixel_flow_x_integral_rad, r.pixel_flow_y_integral_rad);
  }
  if (flow > 0) stats.rotation_share = rotation / flow;
  if (!log.empty()) {
    stats.mean_quality = quality_sum / log.size();
    stats.valid_readout_fraction = double(valid_readouts) / log.size();
  }
  if (frames > 0) stats.valid_frame_fraction = double(valid_frames) / frames;
  return stats;
}

}  // namespace tunnelsim::sim
