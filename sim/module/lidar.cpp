#include "sim/module/lidar.hpp"

#include <cmath>

namespace tunnelsim::sim {

LidarLite::LidarLite(LidarOptions options, uint64_t seed, LidarFaults faults, uint64_t fault_seed)
    : o_(options),
      faults_(faults),
      rng_(seed),
      fault_rng_(fault_seed),
      dropouts_(faults.dropout_rate_hz, faults.dropout_s, fault_seed ^ 0x9E3779B97F4A7C15ull) {}

int LidarLite::healthy(double true_range_m) {
  const double noisy_m = true_range_m + o_.noise_m * normal_(rng_);
  if (!std::isfinite(true_range_m) || true_range_m < o_.min_range_m || true_range_m > o_.max_range_m) {
    return 0;
  }
  const double raw_cm = (noisy_m * 100.0 - o_.calibration_offset_cm) / o_.calibration_scale;
  return static_cast<int>(std::max(0L, std::lround(raw_cm)));
}

int LidarLite::measure(double t_s, double true_range_m) {
  const LidarFaults& f = faults_;
  // The pulse travels what the faults make of the true range; the noise stream is drawn for
  // every reading, so a fault leaves the healthy readings' noise as it was.
  double range_m = true_range_m + f.bias_drift_m_per_s * t_s;
  if (f.spike_probability > 0 && std::uniform_real_distribution<double>()(fault_rng_) < f.spike_probability) {
    range_m += std::uniform_real_distribution<double>(0.0, f.spike_extra_m)(fault_rng_);
  }
  int raw_cm = healthy(range_m);
  if (dropouts_.active(t_s)) raw_cm = 0;
  if (inWindow(t_s, f.stuck_at_s, f.stuck_for_s)) raw_cm = last_raw_cm_;
  last_raw_cm_ = raw_cm;
  return raw_cm;
}

}  // namespace tunnelsim::sim
