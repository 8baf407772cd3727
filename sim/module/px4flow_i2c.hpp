#pragma once
// The PX4Flow's `i2c_integral_frame` (register 0x16) and the accumulator behind it
// (`update_TX_buffer` in PX4/Flow src/modules/flow/i2c.c), with the firmware's integer types,
// so its overflows and truncations happen here too.

#include <cstdint>

#include "estimator/sensor_log.hpp"
#include "sim/module/flow_method.hpp"

namespace tunnelsim::sim {

/// sizeof(i2c_integral_frame) on the Cortex-M4: 25 payload bytes padded to 28. The firmware's
/// I2C handler sets `stop_accumulation` when its transmit index reaches 27 (sizeof − 1).
inline constexpr int kIntegralFrameBytes = 28;

/// The 25-byte payload exactly as it goes over the bus.
struct I2cIntegralFrame {
  uint16_t frame_count_since_last_readout = 0;
  int16_t pixel_flow_x_integral = 0;  ///< mrad × 10 (= rad × 10000)
  int16_t pixel_flow_y_integral = 0;
  int16_t gyro_x_rate_integral = 0;   ///< mrad × 10
  int16_t gyro_y_rate_integral = 0;
  int16_t gyro_z_rate_integral = 0;
  uint32_t integration_timespan = 0;  ///< µs
  uint32_t sonar_timestamp = 0;       ///< µs since the last sonar reading
  uint16_t ground_distance = 0;       ///< mm
  int16_t gyro_temperature = 0;       ///< °C × 100
  uint8_t qual = 0;
};

/// float -> int16 as the Cortex-M4 does it: VCVT truncates toward zero and saturates to int32,
/// the halfword store keeps the low 16 bits.
int16_t armFloatToInt16(float value);

class IntegralAccumulator {
 public:
  explicit IntegralAccumulator(float focal_length_mm = 16.0f) : focal_length_mm_(focal_length_mm) {}

  /// Called once per camera frame, after compute_flow, with the boot time of that frame.
  void onFrame(uint32_t boot_time_us, const FlowOutput& flow, const GyroRates& gyro);
  /// An I2C read of `bytes` bytes from register 0x16: the frame as of the last camera frame.
  /// A read of the whole padded frame clears the accumulators when the next camera frame
  /// arrives (the firmware's stop_accumulation flag); a shorter read (e.g. the 25 payload bytes
  /// only) leaves them running, so the next read carries this one's sums too.
  I2cIntegralFrame read(int bytes = kIntegralFrameBytes);

  void setGyroTemperature(int16_t centi_degc) { gyro_temperature_ = centi_degc; }

 private:
  float focal_length_mm_;
  bool stop_accumulation_ = false;
  float accumulated_flow_x_ = 0, accumulated_flow_y_ = 0;  // mrad, as in the firmware
  float accumulated_gyro_x_ = 0, accumulated_gyro_y_ = 0, accumulated_gyro_z_ = 0;
  uint16_t accumulated_framecount_ = 0;
  uint16_t accumulated_quality_ = 0;  // uint16 in firmware: wraps past 257 frames of quality 255
  uint32_t integration_timespan_ = 0;
  uint32_t last_time_ = 0;            // 0 at boot: the first valid frame's span starts at boot
  int16_t gyro_temperature_ = 2500;
  I2cIntegralFrame latest_;
};

/// The logger's view of one read: SI units, stamped with the logger's time and lidar reading.
estimator::Readout toReadout(const I2cIntegralFrame& frame, int64_t t_us, int range_raw_cm);

}  // namespace tunnelsim::sim
