#include "estimator/px4_ulog.hpp"

#include <algorithm>
#include <cstdint>

#include "estimator/packed_bytes.hpp"
#include "estimator/ulog.hpp"

namespace tunnelsim::estimator {

namespace {

// The layouts PX4 1.14's logger writes: each message's fields, largest first, then padding.
const char* const kFlowFormat =
    "sensor_optical_flow:uint64_t timestamp;uint64_t timestamp_sample;uint32_t device_id;float[2] pixel_flow;"
    "float[3] delta_angle;float distance_m;uint32_t integration_timespan_us;uint32_t error_count;float max_flow_rate;"
    "float min_ground_distance;float max_ground_distance;bool delta_angle_available;bool distance_available;"
    "uint8_t quality;uint8_t mode;uint8_t[4] _padding0";
const char* const kRangeFormat =
    "distance_sensor:uint64_t timestamp;uint32_t device_id;float min_distance;float max_distance;float current_distance;"
    "float variance;float h_fov;float v_fov;float[4] q;int8_t signal_quality;uint8_t type;uint8_t orientation;"
    "uint8_t[1] _padding0";
const char* const kImuFormat =
    "sensor_combined:uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;int32_t accelerometer_timestamp_relative;"
    "float[3] accelerometer_m_s2;uint32_t accelerometer_integral_dt;uint8_t accelerometer_clipping;uint8_t gyro_clipping;"
    "uint8_t accel_calibration_count;uint8_t gyro_calibration_count";
const char* const kTruthFormat =
    "vehicle_local_position_groundtruth:uint64_t timestamp;uint64_t timestamp_sample;float x;float y;float z;"
    "bool xy_valid;bool z_valid;uint8_t[6] _padding0";
const char* const kAttitudeTruthFormat =
    "vehicle_attitude_groundtruth:uint64_t timestamp;uint64_t timestamp_sample;float[4] q;float[4] delta_q_reset;"
    "uint8_t quat_reset_counter;uint8_t[7] _padding0";

// The PX4Flow's and the Lidar Lite v3's data sheets: the flow's limit, the ranges.
constexpr float kMaxFlowRate = 7.4f, kFlowMinRange = 0.3f, kFlowMaxRange = 5.0f;
constexpr float kLidarMin = 0.05f, kLidarMax = 40.0f;
constexpr uint8_t kLaserType = 0, kDownward = 25;  // distance_sensor's MAV_DISTANCE_SENSOR_LASER, ROTATION_DOWNWARD_FACING
constexpr uint32_t kFlowDevice = 1, kLidarDevice = 2;

}  // namespace

void writePx4ULog(std::ostream& out, const SensorLog& log, const MeasurementOptions& calibration, const FlownPath& truth,
                  const std::string& system_name) {
  ULogWriter w(out, 0);
  w.info("sys_name", system_name);
  w.format(kFlowFormat);
  w.format(kRangeFormat);
  w.format(kImuFormat);
  const bool has_truth = !truth.positions.empty() || !truth.attitudes.empty();
  if (has_truth) w.format(kTruthFormat), w.format(kAttitudeTruthFormat);
  const uint16_t flow = w.subscribe("sensor_optical_flow"), range = w.subscribe("distance_sensor");
  const uint16_t imu = w.subscribe("sensor_combined");
  const uint16_t position = has_truth ? w.subscribe("vehicle_local_position_groundtruth") : 0;
  const uint16_t attitude = has_truth ? w.subscribe("vehicle_attitude_groundtruth") : 0;
  // The truth up to a time (all of it at the end), so that the file's data runs in time order.
  size_t next_position = 0, next_attitude = 0;
  const auto truthUntil = [&](int64_t until_us) {
    for (; next_position < truth.positions.size() && truth.positions[next_position].t_us <= until_us; ++next_position) {
      const TimedPosition& p = truth.positions[next_position];
      w.data(position, PackedBytes().u64(uint64_t(p.t_us)).u64(uint64_t(p.t_us)).f32(float(p.x)).f32(float(p.y))
                           .f32(float(p.z)).u8(1).u8(1).bytes());
    }
    for (; next_attitude < truth.attitudes.size() && truth.attitudes[next_attitude].t_us <= until_us; ++next_attitude) {
      const TimedAttitude& a = truth.attitudes[next_attitude];
      w.data(attitude, PackedBytes().u64(uint64_t(a.t_us)).u64(uint64_t(a.t_us)).f32(float(a.q[0])).f32(float(a.q[1]))
                           .f32(float(a.q[2])).f32(float(a.q[3])).f32(0).f32(0).f32(0).f32(0).u8(0).bytes());
    }
  };
  for (size_t k = 0; k < log.size(); ++k) {
    const Readout& r = log[k];
    const uint64_t t = uint64_t(r.t_us);
    truthUntil(r.t_us);
    const float d = float(readoutRange_m(r, calibration));
    w.data(range, PackedBytes().u64(t).u32(kLidarDevice).f32(kLidarMin).f32(kLidarMax).f32(d).f32(0).f32(0.01f).f32(0.01f)
                      .f32(1).f32(0).f32(0).f32(0).i8(d > 0 ? -1 : 0).u8(kLaserType).u8(kDownward).bytes());
    w.data(flow, PackedBytes().u64(t).u64(t).u32(kFlowDevice).f32(float(r.pixel_flow_x_integral_rad))
                     .f32(float(r.pixel_flow_y_integral_rad)).f32(float(r.gyro_x_rate_integral_rad))
                     .f32(float(r.gyro_y_rate_integral_rad)).f32(float(r.gyro_z_rate_integral_rad)).f32(0)
                     .u32(r.integration_timespan_us).u32(0).f32(kMaxFlowRate).f32(kFlowMinRange).f32(kFlowMaxRange)
                     .u8(1).u8(0).u8(uint8_t(std::clamp(r.quality, 0, 255))).u8(0).bytes());
    if (k == 0 || r.imu_samples == 0) continue;  // no accelerometer sum to log
    const uint32_t dt_us = uint32_t(r.t_us - log[k - 1].t_us);
    const double dt_s = dt_us * 1e-6, ts_s = r.integration_timespan_us * 1e-6;
    const auto rate = [&](double angle) { return ts_s > 0 ? float(angle / ts_s) : 0.0f; };
    w.data(imu, PackedBytes().u64(t).f32(rate(r.gyro_x_rate_integral_rad)).f32(rate(r.gyro_y_rate_integral_rad))
                    .f32(rate(r.gyro_z_rate_integral_rad)).u32(r.integration_timespan_us).i32(0)
                    .f32(float(r.imu_dv_x_mps / dt_s)).f32(float(r.imu_dv_y_mps / dt_s)).f32(float(r.imu_dv_z_mps / dt_s))
                    .u32(dt_us).u8(0).u8(0).u8(0).u8(0).bytes());
  }
  truthUntil(INT64_MAX);
}

}  // namespace tunnelsim::estimator
