#include "sim/module/px4flow_i2c.hpp"

#include "sim/module/px4flow.hpp"

#include <cmath>
#include <limits>

namespace tunnelsim::sim {

int16_t armFloatToInt16(float value) {
  int32_t wide;
  if (std::isnan(value)) wide = 0;
  else if (value >= 2147483647.0f) wide = std::numeric_limits<int32_t>::max();
  else if (value <= -2147483648.0f) wide = std::numeric_limits<int32_t>::min();
  else wide = static_cast<int32_t>(value);  // truncates toward zero
  return static_cast<int16_t>(static_cast<uint16_t>(static_cast<uint32_t>(wide) & 0xFFFFu));
}

void IntegralAccumulator::onFrame(uint32_t now_us, const FlowOutput& flow, const GyroRates& gyro) {
  const float focal_px = px4flowFocalLengthPx(focal_length_mm_);
  if (stop_accumulation_) {
    integration_timespan_ = 0;
    accumulated_flow_x_ = accumulated_flow_y_ = 0;
    accumulated_framecount_ = 0;
    accumulated_quality_ = 0;
    accumulated_gyro_x_ = accumulated_gyro_y_ = accumulated_gyro_z_ = 0;
    stop_accumulation_ = false;
  }
  if (flow.quality > 0) {  // quality-0 frames are left out of sums and of the timespan
    const uint32_t delta = now_us - last_time_;
    integration_timespan_ += delta;
    // Milliradians, as the firmware accumulates them (axes swapped: x flow is rotation about y;
    // `· -1.0f` is the build's subtraction).
    accumulated_flow_x_ += flow.flow_y_px * 1000.0f / focal_px;
    accumulated_flow_y_ -= flow.flow_x_px * 1000.0f / focal_px;
    // `acc += rate * dt * 0.001f`, as the M4F build computes it: rate · 0.001f rounded, then one
    // fused multiply-add of dt onto the sum.
    const float dt = float(delta);
    accumulated_gyro_x_ = std::fma(dt, gyro.x * 0.001f, accumulated_gyro_x_);
    accumulated_gyro_y_ = std::fma(dt, gyro.y * 0.001f, accumulated_gyro_y_);
    accumulated_gyro_z_ = std::fma(dt, gyro.z * 0.001f, accumulated_gyro_z_);
    ++accumulated_framecount_;
    accumulated_quality_ = static_cast<uint16_t>(accumulated_quality_ + flow.quality);
  }
  last_time_ = now_us;

  I2cIntegralFrame latest;
  latest.frame_count_since_last_readout = accumulated_framecount_;
  latest.gyro_x_rate_integral = armFloatToInt16(accumulated_gyro_x_ * 10.0f);  // mrad × 10
  latest.gyro_y_rate_integral = armFloatToInt16(accumulated_gyro_y_ * 10.0f);
  latest.gyro_z_rate_integral = armFloatToInt16(accumulated_gyro_z_ * 10.0f);
  latest.pixel_flow_x_integral = armFloatToInt16(accumulated_flow_x_ * 10.0f);
  latest.pixel_flow_y_integral = armFloatToInt16(accumulated_flow_y_ * 10.0f);
  latest.integration_timespan = integration_timespan_;
  latest.ground_distance = 0;       // no sonar on this module
  latest.sonar_timestamp = now_us;  // no sonar reading ever: time since boot
  // The firmware divides by a count that can be 0 here; we define that case as quality 0.
  latest.qual = accumulated_framecount_ == 0
                     ? 0
                     : static_cast<uint8_t>(accumulated_quality_ / accumulated_framecount_);
  latest.gyro_temperature = gyro_temperature_;
  if (readout_done_) published_ = latest;
}

I2cIntegralFrame IntegralAccumulator::beginRead() {
  readout_done_ = false;
  return published_;
}

void IntegralAccumulator::endRead(int bytes) {
  if (bytes >= kFrameEndingReadBytes) readout_done_ = stop_accumulation_ = true;
}

I2cIntegralFrame IntegralAccumulator::read(int bytes) {
  const I2cIntegralFrame frame = beginRead();
  endRead(bytes);
  return frame;
}

void IntegralAccumulator::reboot() {
  const int16_t temperature = gyro_temperature_;
  *this = IntegralAccumulator(focal_length_mm_);
  gyro_temperature_ = temperature;
}

estimator::Readout toReadout(const I2cIntegralFrame& f, int64_t t_us, int range_raw_cm) {
  estimator::Readout r;
  r.t_us = t_us;
  r.frame_count_since_last_readout = f.frame_count_since_last_readout;
  r.pixel_flow_x_integral_rad = f.pixel_flow_x_integral / 10000.0;
  r.pixel_flow_y_integral_rad = f.pixel_flow_y_integral / 10000.0;
  r.gyro_x_rate_integral_rad = f.gyro_x_rate_integral / 10000.0;
  r.gyro_y_rate_integral_rad = f.gyro_y_rate_integral / 10000.0;
  r.gyro_z_rate_integral_rad = f.gyro_z_rate_integral / 10000.0;
  r.integration_timespan_us = f.integration_timespan;
  r.sonar_timestamp_us = f.sonar_timestamp;
  r.ground_distance_m = f.ground_distance / 1000.0;
  r.gyro_temperature_degc = f.gyro_temperature / 100.0;
  r.quality = f.qual;
  r.range_raw_cm = range_raw_cm;
  return r;
}

}  // namespace tunnelsim::sim
