#include "estimator/mavlink.hpp"

#include <algorithm>
#include <cmath>

#include "estimator/packed_bytes.hpp"

namespace tunnelsim::estimator {

namespace {

constexpr uint8_t kMagicV2 = 0xFD;
// Each message's id, and the CRC_EXTRA its definition's fields give (common.xml).
constexpr uint32_t kOpticalFlowRad = 106, kDistanceSensor = 132;
constexpr uint8_t kOpticalFlowRadExtra = 138, kDistanceSensorExtra = 85;
// The Lidar Lite v3's range, and MAVLink's names for what it is and where it looks.
constexpr uint16_t kMinCm = 5, kMaxCm = 4000;
constexpr uint8_t kLaser = 0, kPitch270 = 25, kUnknownCovariance = 255, kInvalidSignal = 1;

}  // namespace

uint16_t mavlinkCrc(const std::string& bytes, uint16_t crc) {
  for (const char c : bytes) {
    uint8_t t = uint8_t(c) ^ uint8_t(crc & 0xFF);
    t ^= uint8_t(t << 4);
    crc = uint16_t((crc >> 8) ^ (uint16_t(t) << 8) ^ (uint16_t(t) << 3) ^ (t >> 4));
  }
  return crc;
}

std::string mavlinkFrame(uint32_t message_id, uint8_t crc_extra, std::string payload, uint8_t sequence, const MavlinkSender& from) {
  // MAVLink 2 leaves out a payload's trailing zeros, keeping at least one byte.
  while (payload.size() > 1 && payload.back() == '\0') payload.pop_back();
  const std::string header = PackedBytes().u8(uint8_t(payload.size())).u8(0).u8(0).u8(sequence).u8(from.system_id)
                                 .u8(from.component_id).u8(message_id & 0xFF).u8((message_id >> 8) & 0xFF)
                                 .u8((message_id >> 16) & 0xFF).bytes();
  const uint16_t crc = mavlinkCrc(std::string(1, char(crc_extra)), mavlinkCrc(header + payload));
  return std::string(1, char(kMagicV2)) + header + payload + PackedBytes().u16(crc).bytes();
}

std::string opticalFlowRad(const Readout& r, double range_m, uint8_t sequence, const MavlinkSender& from) {
  const int16_t temperature = int16_t(std::clamp(std::lround(r.gyro_temperature_degc * 100), -32768L, 32767L));
  const std::string payload = PackedBytes().u64(uint64_t(std::max<int64_t>(r.t_us, 0))).u32(r.integration_timespan_us)
                                  .f32(float(r.pixel_flow_x_integral_rad)).f32(float(r.pixel_flow_y_integral_rad))
                                  .f32(float(r.gyro_x_rate_integral_rad)).f32(float(r.gyro_y_rate_integral_rad))
                                  .f32(float(r.gyro_z_rate_integral_rad)).u32(0).f32(range_m > 0 ? float(range_m) : -1.0f)
                                  .i16(temperature).u8(0).u8(uint8_t(std::clamp(r.quality, 0, 255))).bytes();
  return mavlinkFrame(kOpticalFlowRad, kOpticalFlowRadExtra, payload, sequence, from);
}

std::string distanceSensor(const Readout& r, double range_m, uint8_t sequence, const MavlinkSender& from) {
  const bool known = range_m > 0;
  const uint16_t cm = known ? uint16_t(std::clamp<long>(std::lround(range_m * 100), 0, 65535)) : 0;
  const std::string payload = PackedBytes().u32(uint32_t(std::max<int64_t>(r.t_us, 0) / 1000)).u16(kMinCm).u16(kMaxCm).u16(cm)
                                  .u8(kLaser).u8(0).u8(kPitch270).u8(kUnknownCovariance).f32(0.01f).f32(0.01f)
                                  .f32(0).f32(0).f32(0).f32(0).u8(known ? 0 : kInvalidSignal).bytes();
  return mavlinkFrame(kDistanceSensor, kDistanceSensorExtra, payload, sequence, from);
}

}  // namespace tunnelsim::estimator
