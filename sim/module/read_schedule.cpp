#include "sim/module/read_schedule.hpp"

#include <cmath>

namespace tunnelsim::sim {

ReadSchedule::ReadSchedule(double rate_hz, double clock_ppm, I2cFaults faults, uint64_t seed)
    : period_us_(1e6 / rate_hz / (1 + clock_ppm * 1e-6)), faults_(faults), rng_(seed), next_(draw()) {}

ReadSchedule::Read ReadSchedule::draw() {
  std::uniform_real_distribution<double> uniform;
  double delay_s = 0;
  if (faults_.read_jitter_s > 0) delay_s += faults_.read_jitter_s * uniform(rng_);
  if (faults_.late_read_probability > 0 && uniform(rng_) < faults_.late_read_probability) {
    delay_s += faults_.late_read_s;
  }
  const bool missed = faults_.missed_read_probability > 0 && uniform(rng_) < faults_.missed_read_probability;
  t_us_ += period_us_ + delay_s * 1e6;
  return {std::llround(t_us_), missed};
}

void ReadSchedule::advance() { next_ = draw(); }

int64_t transferDuration_us(int bytes, double clock_hz) {
  return std::llround((3 + bytes) * 9 / clock_hz * 1e6);
}

}  // namespace tunnelsim::sim
