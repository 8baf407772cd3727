#include "sim/module/faults.hpp"

#include <algorithm>
#include <limits>

namespace tunnelsim::sim {

BurstProcess::BurstProcess(double rate_hz, double mean_s, uint64_t seed)
    : rate_hz_(rate_hz), mean_s_(mean_s), rng_(seed) {
  drawNext(0.0);
}

void BurstProcess::drawNext(double from_s) {
  if (rate_hz_ <= 0) {
    start_s_ = end_s_ = std::numeric_limits<double>::infinity();
    return;
  }
  start_s_ = from_s + std::exponential_distribution<double>(rate_hz_)(rng_);
  end_s_ = start_s_ + (mean_s_ > 0 ? std::exponential_distribution<double>(1.0 / mean_s_)(rng_) : 0.0);
}

bool BurstProcess::active(double t_s) {
  while (t_s >= end_s_) drawNext(end_s_);
  return t_s >= start_s_;
}

double fogShare(const CameraFaults& f, double t_s) {
  if (f.fog_start_s < 0 || t_s <= f.fog_start_s) return 0.0;
  return std::min(f.fog_max, (t_s - f.fog_start_s) * f.fog_per_s);
}

const cv::Mat& faultedRadiance(const cv::Mat& radiance, double flash_gain, double fog_share, cv::Mat& scratch) {
  if (flash_gain == 0 && fog_share == 0) return radiance;
  const double veil = fog_share > 0 ? cv::mean(radiance)[0] : 0.0;
  radiance.convertTo(scratch, -1, (1 + flash_gain) * (1 - fog_share), (1 + flash_gain) * fog_share * veil);
  return scratch;
}

}  // namespace tunnelsim::sim
