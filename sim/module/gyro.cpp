#include "sim/module/gyro.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

double GyroOptions::digit_rad_s() const {
  return range_dps * (8.75e-3 / 250.0) * M_PI / 180.0;
}

double GyroOptions::fullScale_rad_s() const {
  return 32767 * digit_rad_s();
}

Eigen::Vector3d chipFromCamera(const Eigen::Vector3d& w) {
  return {-w.y(), w.x(), w.z()};
}

Gyro::Gyro(GyroOptions options, GyroFaults faults, uint64_t seed)
    : o_(options), faults_(faults), rng_(seed), noise_(0.0, options.noise_rad_s) {}

namespace {
int16_t digits(double rate_rad_s, double digit_rad_s) {
  return static_cast<int16_t>(std::clamp(std::round(rate_rad_s / digit_rad_s), -32768.0, 32767.0));
}
}  // namespace

GyroRegisters Gyro::steady(const Eigen::Vector3d& true_rad_s) const {
  const Eigen::Vector3d omega = chipFromCamera(true_rad_s + o_.bias_rad_s);
  const double digit = o_.digit_rad_s();
  return {digits(omega.x(), digit), digits(omega.y(), digit), digits(omega.z(), digit)};
}

GyroRegisters Gyro::read(double t_s, const Eigen::Vector3d& true_rad_s) {
  Eigen::Vector3d bias = o_.bias_rad_s;
  if (faults_.bias_step_at_s >= 0 && t_s >= faults_.bias_step_at_s) bias += faults_.bias_step_rad_s;
  const Eigen::Vector3d omega = chipFromCamera(true_rad_s + bias);
  const bool stuck = inWindow(t_s, faults_.stuck_at_s, faults_.stuck_for_s);
  const double digit = o_.digit_rad_s();
  auto axis = [&](double w) {
    const double noisy = w + noise_(rng_);  // drawn stuck or not: the noise's stream stays the same
    return stuck ? int16_t{32767} : digits(noisy, digit);
  };
  const int16_t x = axis(omega.x()), y = axis(omega.y()), z = axis(omega.z());
  return {x, y, z};
}

}  // namespace tunnelsim::sim
