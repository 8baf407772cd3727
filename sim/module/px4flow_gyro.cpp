#include "sim/module/px4flow_gyro.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

float px4flowGyroScale(double range_dps) {
  const float digit_mdps = float(range_dps * (8.75 / 250.0));  // the firmware's 8.75, 17.5, 70
  return (digit_mdps * (1.0f / 1000.0f)) * (float(M_PI) * (1.0f / 180.0f));
}

GyroRates Px4FlowGyroRead::read(const GyroRegisters& chip) {
  // `offset = (1 − gain)·offset + gain·raw·scale; rate = raw·scale − offset`, as the M4F build
  // computes it: x rounds raw·scale once and reuses it; y and z fold gain·scale first and fuse
  // the subtraction. Each offset update is one fused multiply-add onto the other term.
  const float keep = 1.0f - kOffsetGain;
  const float gain_scale = scale_ * kOffsetGain;
  const float x = float(chip.x), y = float(chip.y), z = float(chip.z);
  const float x_scaled = x * scale_;
  offset_y_ = std::fma(offset_y_, keep, gain_scale * y);
  offset_x_ = std::fma(offset_x_, keep, x_scaled * kOffsetGain);
  offset_z_ = std::fma(offset_z_, keep, gain_scale * z);
  const float rate_x = x_scaled - offset_x_;
  const float rate_y = std::fma(y, scale_, -offset_y_);
  const float rate_z = std::fma(z, scale_, -offset_z_);
  return {rate_y, -rate_x, rate_z};
}

void Px4FlowGyroRead::settle(const GyroRegisters& at_rest, int64_t reads) {
  // The offsets converge to their float fixed point well within 400,000 reads (0.9999^400000
  // is 4e-18): what a board up for longer has settled to.
  for (int64_t k = 0; k < std::min<int64_t>(reads, 400000); ++k) read(at_rest);
}

}  // namespace tunnelsim::sim
