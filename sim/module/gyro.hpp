#pragma once
// The PX4Flow's L3GD20 gyro: the true rotation rate plus bias, white noise and faults, in the
// chip's own axes as its output registers hold it (signed digits, saturating at int16). The
// firmware's reading of those registers is sim/module/px4flow_gyro.hpp.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

#include "sim/module/faults.hpp"

namespace tunnelsim::sim {

struct GyroOptions {
  double noise_rad_s = 0.002;                   ///< white noise σ per frame sample
  Eigen::Vector3d bias_rad_s{0.0, 0.0, 0.0};    ///< constant bias, camera frame
  double temperature_degc = 25.0;               ///< reported gyro temperature
  /// GYRO_SENS_DPS (the firmware's 250, 500 or 2000 dps): the L3GD20 then reads at most
  /// 32767 digits of 8.75, 17.5 or 70 mdps, 1.147 × the setting.
  double range_dps = 250.0;
  /// The L3GD20's output data rate and low-pass bandwidth as the firmware sets them (760 Hz,
  /// 30 Hz): its output lags a changing rate by about 1/(2π·30 Hz) ≈ 5 ms. 0: the true rate.
  double output_rate_hz = 760.0;
  double bandwidth_hz = 30.0;
  /// One digit of the output registers at range_dps (8.75, 17.5 or 70 mdps), in rad/s.
  double digit_rad_s() const;
  double fullScale_rad_s() const;
};

/// The L3GD20's OUT_X, OUT_Y and OUT_Z registers: two's complement digits in the chip's axes.
struct GyroRegisters {
  int16_t x = 0, y = 0, z = 0;
};

/// A rate in the camera frame (x along the image's rows, y down its columns, z the optical axis:
/// the frame the flow is measured in) as the chip's axes see it on the PX4Flow board. The
/// firmware's main loop undoes it (flow x = chip y, flow y = −chip x), so the board's mounting is
/// that mapping's inverse.
Eigen::Vector3d chipFromCamera(const Eigen::Vector3d& camera_rad_s);

/// The L3GD20's output register: the true rate sampled at output_rate_hz through a one-pole
/// low-pass at bandwidth_hz (the datasheet gives the cut-off, not the order: one pole is our
/// assumption), holding the last sample between samples.
class GyroOutputFilter {
 public:
  explicit GyroOutputFilter(const GyroOptions& o)
      : period_s_(o.output_rate_hz > 0 ? 1.0 / o.output_rate_hz : 0.0),
        alpha_(o.bandwidth_hz > 0 && o.output_rate_hz > 0 ? 1.0 - std::exp(-2.0 * M_PI * o.bandwidth_hz / o.output_rate_hz)
                                                          : 1.0) {}
  /// The register at time t (non-decreasing between calls), for a true rate rate_at(τ).
  template <class RateAt>
  Eigen::Vector3d at(double t_s, RateAt&& rate_at) {
    if (period_s_ == 0.0 || alpha_ == 1.0) return rate_at(t_s);
    if (samples_ == 0) output_ = rate_at(0.0);  // settled on the rate at power-up
    for (double t = samples_ * period_s_; t <= t_s; t = ++samples_ * period_s_) output_ += alpha_ * (rate_at(t) - output_);
    return output_;
  }

 private:
  double period_s_, alpha_;
  int64_t samples_ = 0;
  Eigen::Vector3d output_ = Eigen::Vector3d::Zero();
};

class Gyro {
 public:
  Gyro(GyroOptions options, GyroFaults faults, uint64_t seed);
  /// The output registers the firmware reads at t, for a true rate in the camera frame: rate,
  /// bias and noise in digits, rounded to the nearest (the datasheet gives the sensitivity, not
  /// the rounding: nearest is our assumption; the noise is 13 digits, so it does not show).
  GyroRegisters read(double t_s, const Eigen::Vector3d& true_rad_s);
  /// The registers for a steady rate, with the bias and without noise or faults.
  GyroRegisters steady(const Eigen::Vector3d& true_rad_s) const;

 private:
  GyroOptions o_;
  GyroFaults faults_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace tunnelsim::sim
