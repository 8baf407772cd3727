#include "sim/module/imu.hpp"

#include <cmath>

#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

double ImuOptions::lsb_mps2() const { return range_g * kGravity_mps2 / 32768.0; }

Accelerometer::Accelerometer(ImuOptions options, uint64_t seed) : o_(options), rng_(seed), unit_(0.0, 1.0) {
  std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI);
  for (int i = 0; i < 3; ++i) {
    bias_[i] = o_.bias_sigma_mps2 * unit_(rng_);
    scale_[i] = 1.0 + o_.scale_error_sigma * unit_(rng_);
    phase_[i] = turn(rng_);
  }
}

Eigen::Vector3d Accelerometer::sample(double t_s, const Eigen::Vector3d& specific_force) {
  const double dt = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = t_s;
  // White noise band-limited by the digital filter: σ = N·√B.
  const double noise_sigma = o_.noise_density_mps2_rt_hz * std::sqrt(o_.bandwidth_hz);
  const double lsb = o_.lsb_mps2();
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    bias_[i] += o_.bias_walk_mps2_rt_s * std::sqrt(dt) * unit_(rng_);
    const double vibration =
        o_.vibration_hz > 0 ? o_.vibration_mps2 * std::sin(2.0 * M_PI * o_.vibration_hz * t_s + phase_[i]) : 0.0;
    const double f = scale_[i] * (specific_force[i] + vibration) + bias_[i] + noise_sigma * unit_(rng_);
    out[i] = std::clamp(std::round(f / lsb), -32768.0, 32767.0) * lsb;
  }
  return out;
}

}  // namespace tunnelsim::sim
