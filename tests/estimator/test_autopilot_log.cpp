// A PX4 flight's ULog as the estimators' input: a field log written out with PX4's topics and
// fields (float32 as PX4 logs them, the range calibrated in metres, the accelerometer as rates
// and their integration time) must give every estimator what the module's CSV gives, bit for
// bit where the inputs are the same values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "estimator/autopilot_log.hpp"
#include "estimator/dataflash.hpp"
#include "estimator/estimators.hpp"

namespace tunnelsim::estimator {
namespace {

using ::testing::HasSubstr;

const std::string kSource = TUNNELSIM_SOURCE_DIR;

// The topics' fields as PX4's message definitions name them, packed as its uORB headers are.
const char* kFlowFormat =
    "sensor_optical_flow:uint64_t timestamp;uint64_t timestamp_sample;uint32_t device_id;float[2] pixel_flow;"
    "float[3] delta_angle;float distance_m;uint32_t integration_timespan_us;uint32_t error_count;float max_flow_rate;"
    "float min_ground_distance;float max_ground_distance;bool delta_angle_available;bool distance_available;"
    "uint8_t quality;uint8_t mode;uint8_t[4] _padding0";
const char* kRangeFormat =
    "distance_sensor:uint64_t timestamp;uint32_t device_id;float min_distance;float max_distance;float current_distance;"
    "float variance;float h_fov;float v_fov;float[4] q;int8_t signal_quality;uint8_t type;uint8_t orientation;"
    "uint8_t[1] _padding0";
const char* kImuFormat =
    "sensor_combined:uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;int32_t accelerometer_timestamp_relative;"
    "float[3] accelerometer_m_s2;uint32_t accelerometer_integral_dt;uint8_t accelerometer_clipping;uint8_t gyro_clipping;"
    "uint8_t accel_calibration_count;uint8_t gyro_calibration_count";

/// The module's calibrated range of a row as the autopilot would log it (float metres), or 0.
float calibratedRange(const Readout& r) {
  const double m = (1.07 * r.range_raw_cm - 100.0) / 100.0;
  return r.range_raw_cm > 0 && m > 0 ? static_cast<float>(m) : 0.0f;
}

struct Flight {
  std::string ulog;
  SensorLog same_inputs;  ///< the CSV's rows with the values the ULog holds (float32, metres)
};

/// The field log as a PX4 ULog: one flow, range and accelerometer sample per readout.
Flight asULog(const SensorLog& csv) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format(kFlowFormat);
  w.format(kRangeFormat);
  w.format(kImuFormat);
  const uint16_t flow = w.subscribe("sensor_optical_flow"), range = w.subscribe("distance_sensor");
  const uint16_t imu = w.subscribe("sensor_combined");
  Flight f;
  for (size_t k = 0; k < csv.size(); ++k) {
    const Readout& r = csv[k];
    const uint64_t t = static_cast<uint64_t>(r.t_us);
    const float px = float(r.pixel_flow_x_integral_rad), py = float(r.pixel_flow_y_integral_rad);
    const float gx = float(r.gyro_x_rate_integral_rad), gy = float(r.gyro_y_rate_integral_rad), gz = float(r.gyro_z_rate_integral_rad);
    w.data(flow, PackedBytes().u64(t).u64(t).u32(1).f32(px).f32(py).f32(gx).f32(gy).f32(gz).f32(0).u32(r.integration_timespan_us)
                     .u32(0).f32(7.4f).f32(0.08f).f32(30).u8(1).u8(0).u8(static_cast<uint8_t>(r.quality)).u8(0).bytes());
    const float d = calibratedRange(r);
    w.data(range, PackedBytes().u64(t).u32(2).f32(0.05f).f32(40).f32(d > 0 ? d : 0).f32(0).f32(0.01f).f32(0.01f)
                      .f32(1).f32(0).f32(0).f32(0).i8(d > 0 ? -1 : 0).u8(0).u8(25).bytes());
    const uint32_t dt_us = k > 0 ? uint32_t(r.t_us - csv[k - 1].t_us) : 0;
    const double dt_s = dt_us * 1e-6;
    const float ax = dt_us ? float(r.imu_dv_x_mps / dt_s) : 0, ay = dt_us ? float(r.imu_dv_y_mps / dt_s) : 0;
    const float az = dt_us ? float(r.imu_dv_z_mps / dt_s) : 0;
    w.data(imu, PackedBytes().u64(t).f32(0).f32(0).f32(0).u32(dt_us).i32(0).f32(ax).f32(ay).f32(az).u32(dt_us)
                    .u8(0).u8(0).u8(0).u8(0).bytes());
    Readout same;
    same.t_us = r.t_us;
    same.pixel_flow_x_integral_rad = px, same.pixel_flow_y_integral_rad = py;
    same.gyro_x_rate_integral_rad = gx, same.gyro_y_rate_integral_rad = gy, same.gyro_z_rate_integral_rad = gz;
    same.integration_timespan_us = r.integration_timespan_us;
    same.quality = r.quality;
    same.range_m = d > 0 ? d : (f.same_inputs.empty() ? 0 : f.same_inputs.back().range_m);
    if (k > 0) {
      same.imu_samples = 1;
      same.imu_dv_x_mps = double(ax) * dt_s, same.imu_dv_y_mps = double(ay) * dt_s, same.imu_dv_z_mps = double(az) * dt_s;
    }
    f.same_inputs.push_back(same);
  }
  f.ulog = out.str();
  return f;
}

std::map<std::string, double> finalDistances(const SensorLog& log) {
  EstimatorsOptions options;
  options.compare_gyro_compensation = true;
  std::map<std::string, double> d;
  for (const auto& [name, track] : runEstimators(options, log)) d[name] = track.distance_m.back();
  return d;
}

TEST(AutopilotLog, AFieldFlightAsAPx4ULogGivesEveryEstimatorTheCsvsDistance) {
  const SensorLog csv = readLogFile(kSource + "/tests/estimator/data/ceiling_leds_50m.csv");
  const Flight flight = asULog(csv);
  const SensorLog from_ulog = fromULog(readULog(flight.ulog, "flight.ulg"));
  ASSERT_EQ(from_ulog.size(), csv.size());
  const auto ulog = finalDistances(from_ulog), same = finalDistances(flight.same_inputs), field = finalDistances(csv);
  ASSERT_EQ(ulog.size(), field.size());
  for (const auto& [name, d] : field) {
    EXPECT_EQ(ulog.at(name), same.at(name)) << name;            // the mapping itself: bit for bit
    EXPECT_NEAR(ulog.at(name), d, 1e-4 * std::abs(d) + 1e-6) << name;  // float32 fields against the CSV's decimals
  }
  EXPECT_GT(field.at("standard"), 10.0);
}

/// The field log as ArduPilot logs it: OF's rates (the PX4Flow backend divides each integral by
/// its integration time, and reads nothing when no frame was valid), a forward rangefinder as
/// instance 0 beside the downward one, RFND in the format before ArduPilot 4.1 (centimetres),
/// and two IMUs. `same_inputs` holds what those values give, taken the way docs/autopilot_logs.md
/// says; `whole_interval` is the CSV with each integral spread over its whole interval, the
/// one case where a rate loses nothing.
struct ArduPilotFlight {
  std::string bin;
  SensorLog same_inputs;
};

ArduPilotFlight asDataFlash(const SensorLog& csv) {
  std::ostringstream out;
  DataFlashWriter w(out);
  w.format(105, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY");
  w.format(106, "RFND", "QBCBB", "TimeUS,Instance,Dist,Stat,Orient");
  w.format(107, "IMU", "QBffffff", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ");
  w.format(108, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds");
  w.write(108, PackedBytes().u64(0).u8(107).text("s#EEEooo", 16).text("F-000000", 16).bytes());
  ArduPilotFlight f;
  std::vector<std::pair<int64_t, double>> increments;  // instance 0's, as the reader forms them
  double latest_range = 0;
  size_t next_increment = 0;
  for (size_t k = 0; k < csv.size(); ++k) {
    const Readout& r = csv[k];
    const uint64_t t = uint64_t(r.t_us);
    const uint16_t cm = uint16_t(std::lround(calibratedRange(r) * 100));
    w.write(106, PackedBytes().u64(t - 5).u8(0).u16(987).u8(4).u8(0).bytes());  // forward: not the floor
    w.write(106, PackedBytes().u64(t - 5).u8(1).u16(cm).u8(cm > 0 ? 4 : 1).u8(25).bytes());
    if (cm > 0) latest_range = cm * 1e-2;
    const double dt_s = k > 0 ? (r.t_us - csv[k - 1].t_us) * 1e-6 : 0.1;
    const float acc[3] = {float(r.imu_dv_x_mps / dt_s), float(r.imu_dv_y_mps / dt_s), float(r.imu_dv_z_mps / dt_s)};
    w.write(107, PackedBytes().u64(t).u8(1).f32(9).f32(9).f32(9).f32(99).f32(99).f32(99).bytes());
    w.write(107, PackedBytes().u64(t).u8(0).f32(0).f32(0).f32(0).f32(acc[0]).f32(acc[1]).f32(acc[2]).bytes());
    if (k > 0) increments.push_back({r.t_us, dt_s});
    if (r.integration_timespan_us == 0) continue;
    const double ts_s = r.integration_timespan_us * 1e-6;
    const float rate[4] = {float(r.pixel_flow_x_integral_rad / ts_s), float(r.pixel_flow_y_integral_rad / ts_s),
                           float(r.gyro_x_rate_integral_rad / ts_s), float(r.gyro_y_rate_integral_rad / ts_s)};
    w.write(105, PackedBytes().u64(t).u8(uint8_t(r.quality)).f32(rate[0]).f32(rate[1]).f32(rate[2]).f32(rate[3]).bytes());
    Readout same;
    same.t_us = r.t_us;
    same.quality = r.quality;
    same.range_m = latest_range;
    const int64_t since = f.same_inputs.empty() ? 0 : r.t_us - f.same_inputs.back().t_us;
    same.integration_timespan_us = uint32_t(since);
    same.pixel_flow_x_integral_rad = rate[0] * (since * 1e-6), same.pixel_flow_y_integral_rad = rate[1] * (since * 1e-6);
    same.gyro_x_rate_integral_rad = rate[2] * (since * 1e-6), same.gyro_y_rate_integral_rad = rate[3] * (since * 1e-6);
    for (; next_increment < increments.size() && increments[next_increment].first <= r.t_us; ++next_increment) {
      if (f.same_inputs.empty()) continue;  // nothing is summed before the first row
      const size_t row = size_t(std::find_if(csv.begin(), csv.end(), [&](const Readout& c) { return c.t_us == increments[next_increment].first; }) - csv.begin());
      const double step = increments[next_increment].second;
      ++same.imu_samples;
      same.imu_dv_x_mps += float(csv[row].imu_dv_x_mps / step) * step;
      same.imu_dv_y_mps += float(csv[row].imu_dv_y_mps / step) * step;
      same.imu_dv_z_mps += float(csv[row].imu_dv_z_mps / step) * step;
    }
    f.same_inputs.push_back(same);
  }
  f.bin = out.str();
  return f;
}

TEST(AutopilotLog, AFieldFlightAsAnArduPilotDataFlashLogGivesEveryEstimatorWhatItsRatesSay) {
  const SensorLog csv = readLogFile(kSource + "/tests/estimator/data/ceiling_leds_50m.csv");
  ArduPilotFlight flight = asDataFlash(csv);
  // The first OF message has no interval before it and takes the one after it.
  ASSERT_GE(flight.same_inputs.size(), 2u);
  const int64_t first = flight.same_inputs[1].t_us - flight.same_inputs[0].t_us;
  Readout& r0 = flight.same_inputs[0];
  const Readout& c0 = *std::find_if(csv.begin(), csv.end(), [](const Readout& c) { return c.integration_timespan_us > 0; });
  const double ts0 = c0.integration_timespan_us * 1e-6;
  r0.integration_timespan_us = uint32_t(first);
  r0.pixel_flow_x_integral_rad = float(c0.pixel_flow_x_integral_rad / ts0) * (first * 1e-6);
  r0.pixel_flow_y_integral_rad = float(c0.pixel_flow_y_integral_rad / ts0) * (first * 1e-6);
  r0.gyro_x_rate_integral_rad = float(c0.gyro_x_rate_integral_rad / ts0) * (first * 1e-6);
  r0.gyro_y_rate_integral_rad = float(c0.gyro_y_rate_integral_rad / ts0) * (first * 1e-6);

  const SensorLog from_bin = fromDataFlash(readDataFlash(flight.bin, "flight.bin"));
  ASSERT_EQ(from_bin.size(), flight.same_inputs.size());
  const auto bin = finalDistances(from_bin), same = finalDistances(flight.same_inputs), field = finalDistances(csv);
  ASSERT_EQ(bin.size(), field.size());
  for (const auto& [name, d] : same) EXPECT_EQ(bin.at(name), d) << name;  // the mapping itself: bit for bit
  EXPECT_GT(bin.at("standard"), 10.0);
}

TEST(AutopilotLog, WhereTheFlowCoversItsWholeIntervalDataFlashGivesTheCsvsDistance) {
  // A rate times its interval is the integral when the PX4Flow integrated the whole interval.
  SensorLog csv = readLogFile(kSource + "/tests/estimator/data/ceiling_leds_50m.csv");
  SensorLog whole;
  for (size_t k = 1; k < csv.size(); ++k) {
    Readout r = csv[k];
    if (r.integration_timespan_us == 0) continue;
    r.integration_timespan_us = uint32_t(r.t_us - (whole.empty() ? csv[k - 1].t_us : whole.back().t_us));
    whole.push_back(r);
  }
  whole.erase(whole.begin());  // the first's interval would be the next one's
  const SensorLog from_bin = fromDataFlash(readDataFlash(asDataFlash(whole).bin, "whole.bin"));
  ASSERT_EQ(from_bin.size(), whole.size());
  const auto bin = finalDistances(SensorLog(from_bin.begin() + 1, from_bin.end()));
  const auto csv_d = finalDistances(SensorLog(whole.begin() + 1, whole.end()));
  for (const auto& name : {"standard", "prediction"}) {
    // float32 rates, and RFND's range in whole centimetres (at most 0.5 cm in about 1.6 m)
    EXPECT_NEAR(bin.at(name), csv_d.at(name), 5e-3 * std::abs(csv_d.at(name))) << name;
  }
}

TEST(AutopilotLog, ARangeOutsideItsLimitsOrOfNoQualityKeepsTheLast) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format(kFlowFormat);
  w.format(kRangeFormat);
  const uint16_t flow = w.subscribe("sensor_optical_flow"), range = w.subscribe("distance_sensor");
  const float ranges[] = {1.5f, 50.0f, 1.7f, 1.9f};  // past max_distance; then fine but quality 0; then fine
  const int8_t quality[] = {-1, -1, 0, 100};
  for (int k = 0; k < 4; ++k) {
    const uint64_t t = 100000 * (k + 1);
    w.data(range, PackedBytes().u64(t - 10).u32(2).f32(0.05f).f32(40).f32(ranges[k]).f32(0).f32(0).f32(0).f32(1).f32(0).f32(0)
                      .f32(0).i8(quality[k]).u8(0).u8(25).bytes());
    w.data(flow, PackedBytes().u64(t).u64(t).u32(1).f32(0.01f).f32(0).f32(0).f32(0).f32(0).f32(0).u32(100000).u32(0).f32(7.4f)
                     .f32(0.08f).f32(30).u8(1).u8(0).u8(200).u8(0).bytes());
  }
  const SensorLog log = fromULog(readULog(out.str(), "t.ulg"));
  ASSERT_EQ(log.size(), 4u);
  EXPECT_EQ(log[0].range_m, 1.5f);
  EXPECT_EQ(log[1].range_m, 1.5f);
  EXPECT_EQ(log[2].range_m, 1.5f);
  EXPECT_EQ(log[3].range_m, 1.9f);
}

TEST(AutopilotLog, TheTopicBeforePx4OneFourteenReadsToo) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format("optical_flow:uint64_t timestamp;float pixel_flow_x_integral;float pixel_flow_y_integral;float gyro_x_rate_integral;"
           "float gyro_y_rate_integral;float gyro_z_rate_integral;float ground_distance_m;uint32_t integration_timespan;"
           "uint32_t time_since_last_sonar_update;uint16_t frame_count_since_last_readout;int16_t gyro_temperature;"
           "uint8_t sensor_id;uint8_t quality;uint8_t[2] _padding0");
  const uint16_t id = w.subscribe("optical_flow");
  w.data(id, PackedBytes().u64(100000).f32(0.02f).f32(-0.01f).f32(0.001f).f32(0).f32(0).f32(1.25f).u32(90000).u32(0).u16(10)
                 .i16(2150).u8(0).u8(180).bytes());
  const SensorLog log = fromULog(readULog(out.str(), "old.ulg"));
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].pixel_flow_x_integral_rad, 0.02f);
  EXPECT_EQ(log[0].gyro_x_rate_integral_rad, 0.001f);
  EXPECT_EQ(log[0].integration_timespan_us, 90000u);
  EXPECT_EQ(log[0].frame_count_since_last_readout, 10);
  EXPECT_EQ(log[0].quality, 180);
  EXPECT_EQ(log[0].range_m, 1.25f);
  EXPECT_DOUBLE_EQ(log[0].gyro_temperature_degc, 21.5);
}

TEST(AutopilotLog, ALogWithoutAFlowTopicNamesTheFile) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format(kRangeFormat);
  w.subscribe("distance_sensor");
  try {
    fromULog(readULog(out.str(), "noflow.ulg"));
    FAIL() << "no error";
  } catch (const LogError& e) {
    EXPECT_THAT(e.what(), HasSubstr("noflow.ulg: no flow topic"));
  }
}

TEST(AutopilotLog, GroundTruthIsThePathLength) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format("vehicle_local_position_groundtruth:uint64_t timestamp;float x;float y;float z");
  const uint16_t id = w.subscribe("vehicle_local_position_groundtruth");
  w.data(id, PackedBytes().u64(0).f32(0).f32(0).f32(0).bytes());
  w.data(id, PackedBytes().u64(1000000).f32(3).f32(4).f32(0).bytes());
  w.data(id, PackedBytes().u64(2000000).f32(3).f32(4).f32(-2).bytes());
  const auto truth = groundTruthFromULog(readULog(out.str(), "t.ulg"));
  ASSERT_TRUE(truth.has_value());
  EXPECT_EQ(truth->distance_m, (std::vector<double>{0, 5, 7}));
}

}  // namespace
}  // namespace tunnelsim::estimator
