#pragma once
// The PX4Flow's `i2c_integral_frame` (register 0x16) and the accumulator behind it
// (`update_TX_buffer` in PX4/Flow src/modules/flow/i2c.c), with the firmware's integer types,
// so its overflows and truncations happen here too.

#include <cstdint>

#include "estimator/sensor_log.hpp"
#include "sim/module/flow_method.hpp"

namespace tunnelsim::sim {

/// sizeof(i2c_integral_frame) on the Cortex-M4: 25 payload bytes padded to 28.
inline constexpr int kIntegralFrameBytes = 28;
/// The shortest read that ends the frame for the firmware. Its I2C handler sets
/// `readout_done_frame2` and `stop_accumulation` once its transmit index reaches 27
/// (sizeof − 1); the index counts bytes loaded into the data register, and an STM32 slave
/// transmitter loads one byte ahead of the one on the wire (TxE rises as a byte starts to
/// shift out), so a read of N bytes loads N + 1: N ≥ 26. The 25 payload bytes alone fall short.
inline constexpr int kFrameEndingReadBytes = 26;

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
  /// An I2C read of `bytes` bytes from register 0x16 with no camera frame during it.
  I2cIntegralFrame read(int bytes = kIntegralFrameBytes);
  /// The same as a transfer with a duration: the register write starts it and the published
  /// buffer goes out; a camera frame before endRead() is written to the other buffer but not
  /// published (the firmware swaps only while the bus is idle), and the frame-ending read then
  /// clears its sums too: that frame's flow never reaches the logger. A read shorter than
  /// kFrameEndingReadBytes never ends: the buffers stop swapping and every later read returns
  /// this same frame, until a read long enough ends it.
  I2cIntegralFrame beginRead();
  void endRead(int bytes);
  /// A board reset: every accumulator, flag and buffer as at power-up.
  void reboot();

  void setGyroTemperature(int16_t centi_degc) { gyro_temperature_ = centi_degc; }
  /// Boot time of the previous frame (0 at power-up: the first valid frame's span then counts
  /// from boot); for a board that was running before the simulation starts.
  void setLastFrameTime(uint32_t boot_time_us) { last_time_ = boot_time_us; }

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
  bool readout_done_ = true;     // the bus is idle: each frame publishes its buffer
  I2cIntegralFrame published_;   // the buffer a read transmits
};

/// The logger's view of one read: SI units, stamped with the logger's time and lidar reading.
estimator::Readout toReadout(const I2cIntegralFrame& frame, int64_t t_us, int range_raw_cm);

}  // namespace tunnelsim::sim
