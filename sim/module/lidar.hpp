#pragma once
// Garmin Lidar Lite v3 on the module: range to the surface along its own axis, noise, 1 cm
// resolution, and the systematic error that the module's calibration r = 1.07·raw − 100 undoes.

#include <cstdint>
#include <random>

#include "sim/module/faults.hpp"

namespace tunnelsim::sim {

struct LidarOptions {
  double rate_hz = 50.0;                ///< measurements per second
  double noise_m = 0.01;                ///< σ of the range noise (datasheet: ±2.5 cm)
  double min_range_m = 0.05;            ///< closer than this: no return (0)
  double max_range_m = 40.0;            ///< farther than this: no return (0)
  double calibration_scale = 1.07;      ///< true_cm = scale·raw_cm + offset_cm
  double calibration_offset_cm = -100;  ///< (the module's calibration, inverted here)
};

class LidarLite {
 public:
  /// `seed` drives the range noise, `fault_seed` the faults (their own stream).
  LidarLite(LidarOptions options, uint64_t seed, LidarFaults faults = {}, uint64_t fault_seed = 0);
  /// The raw reading (integer cm) at time t for a true range; 0 when there is no return.
  /// Calls come in time order.
  int measure(double t_s, double true_range_m);
  const LidarOptions& options() const { return o_; }

 private:
  int healthy(double true_range_m);
  LidarOptions o_;
  LidarFaults faults_;
  std::mt19937_64 rng_, fault_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  BurstProcess dropouts_;
  int last_raw_cm_ = 0;
};

}  // namespace tunnelsim::sim
