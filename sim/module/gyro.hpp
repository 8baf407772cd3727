#pragma once
// The PX4Flow's L3GD20 gyro: the true rotation rate plus bias, white noise and faults, clipped
// to the full scale of its range setting.

#include <Eigen/Core>
#include <random>

#include "sim/module/faults.hpp"
#include "sim/module/flow_method.hpp"

namespace tunnelsim::sim {

struct GyroOptions {
  double noise_rad_s = 0.002;                   ///< white noise σ per frame sample
  Eigen::Vector3d bias_rad_s{0.0, 0.0, 0.0};    ///< constant bias, camera frame
  double temperature_degc = 25.0;               ///< reported gyro temperature
  /// GYRO_SENS_DPS (the firmware's 250, 500 or 2000 dps): the L3GD20 then reads at most
  /// 32767 digits of 8.75, 17.5 or 70 mdps, 1.147 × the setting.
  double range_dps = 250.0;
  double fullScale_rad_s() const;
};

class Gyro {
 public:
  Gyro(GyroOptions options, GyroFaults faults, uint64_t seed);
  /// The rates the firmware reads with the frame at t, for a true rate in the camera frame.
  GyroRates read(double t_s, const Eigen::Vector3d& true_rad_s);

 private:
  GyroOptions o_;
  GyroFaults faults_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace tunnelsim::sim
