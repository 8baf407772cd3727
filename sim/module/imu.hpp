#pragma once
// The Teensy's accelerometer, an MPU-6050-class MEMS part on the module board: the specific
// force in the camera frame, with turn-on bias, bias random walk, scale error, white noise,
// the carrier's vibration, clipping and the 16-bit quantisation, sampled at rate_hz. The
// Teensy sums the samples between two reads of the PX4Flow into one velocity increment.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace tunnelsim::sim {

struct ImuOptions {
  bool enabled = true;                     ///< an accelerometer on the module
  double rate_hz = 500.0;                  ///< samples per second (the Teensy polls it)
  double noise_density_mps2_rt_hz = 3.9e-3;  ///< MPU-6050: 400 µg/√Hz (datasheet)
  double bandwidth_hz = 94.0;              ///< its digital low-pass setting (DLPF_CFG = 2)
  double bias_sigma_mps2 = 0.1;            ///< turn-on bias per axis left after a level calibration
  double bias_walk_mps2_rt_s = 2e-4;       ///< the bias's random walk
  double scale_error_sigma = 0.01;         ///< per-axis scale factor error
  double vibration_mps2 = 0.3;             ///< vibration amplitude per axis: the carrier's steps, a UAV's motors
  /// Its frequency; 0: the carrier's heel strikes, twice its gait's frequency (the trajectory's
  /// surge_frequency_hz, when it surges). A UAV's motors: 100–200 Hz.
  double vibration_hz = 0.0;
  double range_g = 4.0;                    ///< full scale ±range_g (the part's 2, 4, 8 or 16 g)
  double lsb_mps2() const;
};

/// What the Teensy has summed since the last row it wrote.
struct ImuSum {
  int samples = 0;
  Eigen::Vector3d dv_mps = Eigen::Vector3d::Zero();
};

class Accelerometer {
 public:
  Accelerometer(ImuOptions options, uint64_t seed);
  /// One sample (m/s², quantised and clipped) for the true specific force at t.
  Eigen::Vector3d sample(double t_s, const Eigen::Vector3d& specific_force);
  double period_s() const { return 1.0 / o_.rate_hz; }

 private:
  ImuOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_;
  Eigen::Vector3d bias_, scale_, phase_;
  double last_t_s_ = 0;
};

}  // namespace tunnelsim::sim
