#pragma once
// The PX4Flow firmware's reading of its gyro (`gyro_read` in PX4-Flow src/modules/flow/gyro.c,
// and its main loop's axis swap): the registers' digits scaled to rad/s, less a running offset
// it learns from them, turned into the flow's axes. In the board's arithmetic: the M4F build
// (see docs/px4flow_emulation.md) fuses and reorders what the source writes, differently for x
// than for y and z.

#include <cstdint>

#include "sim/module/flow_method.hpp"
#include "sim/module/gyro.hpp"

namespace tunnelsim::sim {

/// gyro_scale: rad/s per digit at GYRO_SENS_DPS 250, 500 or 2000, as the firmware build holds it
/// (its compiler folds `factor / 1000 · π / 180` through reciprocals: 1 ulp above the value
/// rounded once).
float px4flowGyroScale(double range_dps);

class Px4FlowGyroRead {
 public:
  /// The gain of the offset's running average, per read (`gyro_offset_lp_gain`): one read a
  /// frame, so a time constant of 10,000 frames, 25 s at 400 Hz.
  static constexpr float kOffsetGain = 0.0001f;

  explicit Px4FlowGyroRead(double range_dps) : scale_(px4flowGyroScale(range_dps)) {}

  /// One gyro_read: each axis's offset moves towards its reading, the reading less the offset is
  /// the rate; then the flow's axes (x = chip y, y = −chip x, z = chip z).
  GyroRates read(const GyroRegisters& chip);
  /// The offsets after `reads` reads of the same registers (a board at rest before the run).
  void settle(const GyroRegisters& at_rest, int64_t reads);
  /// A reset: the offsets start again from 0, as at power-up.
  void reboot() { offset_x_ = offset_y_ = offset_z_ = 0; }

 private:
  float scale_;
  float offset_x_ = 0, offset_y_ = 0, offset_z_ = 0;  ///< rad/s, chip axes; 0 at power-up
};

}  // namespace tunnelsim::sim
