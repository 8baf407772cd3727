#include "sim/module/lidar.hpp"

#include <cmath>

namespace tunnelsim::sim {

int LidarLite::measure(double true_range_m) {
  const double noisy_m = true_range_m + o_.noise_m * normal_(rng_);
  if (!std::isfinite(true_range_m) || true_range_m < o_.min_range_m || true_range_m > o_.max_range_m) {
    return 0;
  }
  const double raw_cm = (noisy_m * 100.0 - o_.calibration_offset_cm) / o_.calibration_scale;
  return static_cast<int>(std::max(0L, std::lround(raw_cm)));
}

}  // namespace tunnelsim::sim
