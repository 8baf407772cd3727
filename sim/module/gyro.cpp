#include "sim/module/gyro.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

double GyroOptions::fullScale_rad_s() const {
  return range_dps * (8.75e-3 * 32767 / 250.0) * M_PI / 180.0;
}

Gyro::Gyro(GyroOptions options, GyroFaults faults, uint64_t seed)
    : o_(options), faults_(faults), rng_(seed), noise_(0.0, options.noise_rad_s) {}

GyroRates Gyro::read(double t_s, const Eigen::Vector3d& true_rad_s) {
  Eigen::Vector3d bias = o_.bias_rad_s;
  if (faults_.bias_step_at_s >= 0 && t_s >= faults_.bias_step_at_s) bias += faults_.bias_step_rad_s;
  const Eigen::Vector3d omega = true_rad_s + bias;
  const double full_scale = o_.fullScale_rad_s();
  const bool stuck = inWindow(t_s, faults_.stuck_at_s, faults_.stuck_for_s);
  auto axis = [&](double w) {
    const double noisy = w + noise_(rng_);
    return float(stuck ? full_scale : std::clamp(noisy, -full_scale, full_scale));
  };
  const float x = axis(omega.x()), y = axis(omega.y()), z = axis(omega.z());
  return {x, y, z};
}

}  // namespace tunnelsim::sim
