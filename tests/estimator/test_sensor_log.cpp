#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator {
namespace {

TEST(SensorLog, RejectsNonIncreasingTimeWithLine) {
  std::stringstream csv;
  Readout a, b;
  a.t_us = 200;
  b.t_us = 100;
  writeLog(csv, {a, b});
  try {
    readLog(csv, "log.csv");
    FAIL() << "expected LogError";
  } catch (const LogError& e) {
    EXPECT_STREQ(e.what(), "log.csv:3: column 't_us': must increase (got 100 after 200)");
  }
}

TEST(SensorLog, ReadsWhatItWrites) {
  Readout a;
  a.t_us = 100000;
  a.pixel_flow_y_integral_rad = 0.0599;
  a.quality = 255;
  a.range_raw_cm = 187;
  Readout b = a;
  b.t_us = 200000;
  b.pixel_flow_x_integral_rad = -0.0001;
  std::stringstream csv;
  writeLog(csv, {a, b});
  const SensorLog back = readLog(csv, "mem");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].t_us, 200000);
  EXPECT_DOUBLE_EQ(back[1].pixel_flow_x_integral_rad, -0.0001);
  EXPECT_DOUBLE_EQ(back[0].pixel_flow_y_integral_rad, 0.0599);
  EXPECT_EQ(back[0].quality, 255);
  EXPECT_EQ(back[0].range_raw_cm, 187);
}

/// A two-row log whose second row has `value` in `column`.
std::string logWith(const std::string& column, const std::string& value) {
  Readout a, b;
  a.t_us = 100000;
  b.t_us = 200000;
  std::stringstream csv;
  writeLog(csv, {a, b});
  std::string text = csv.str();
  const std::vector<std::string>& columns = logColumns();
  const size_t k = std::find(columns.begin(), columns.end(), column) - columns.begin();
  size_t row = text.find('\n', text.find('\n') + 1) + 1;  // start of the second data row
  for (size_t i = 0; i < k; ++i) row = text.find(',', row) + 1;
  const size_t end = text.find_first_of(",\n", row);
  return text.replace(row, end - row, value);
}

TEST(SensorLog, ReportsMissingColumnAndBadCell) {
  std::stringstream missing("t_us,qual\n1,2\n");
  EXPECT_THROW(
      {
        try {
          readLog(missing, "a.csv");
        } catch (const LogError& e) {
          EXPECT_STREQ(e.what(), "a.csv:1: header lacks column 'frame_count_since_last_readout'");
          throw;
        }
      },
      LogError);
  std::stringstream bad(logWith("range_raw_cm", "x"));
  try {
    readLog(bad, "b.csv");
    FAIL();
  } catch (const LogError& e) {
    EXPECT_STREQ(e.what(), "b.csv:3: column 'range_raw_cm': expected a number, got 'x'");
  }
}

TEST(SensorLog, RejectsValuesTheModuleCannotWrite) {
  const std::pair<const char*, const char*> impossible[] = {
      {"pixel_flow_x_integral_rad", "nan"}, {"pixel_flow_y_integral_rad", "inf"},
      {"pixel_flow_y_integral_rad", "99"},  // int16 rad·10⁴ ends at ±3.2767
      {"gyro_z_rate_integral_rad", "-3.2769"}, {"qual", "999"}, {"qual", "12.5"},
      {"range_raw_cm", "-5"}, {"frame_count_since_last_readout", "70000"},
      {"integration_timespan_us", "-1"}, {"t_us", "1e300"}, {"ground_distance_m", "-0.1"},
      {"imu_samples", "-1"}, {"imu_dv_x_mps", "nan"}, {"imu_dv_z_mps", "1e9"}};
  for (const auto& [column, value] : impossible) {
    std::stringstream in(logWith(column, value));
    try {
      readLog(in, "f.csv");
      ADD_FAILURE() << column << " = " << value << " was accepted";
    } catch (const LogError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(std::string("f.csv:3: column '") + column + "': expected ", 0), 0u) << message;
      EXPECT_NE(message.find(std::string("got '") + value + "'"), std::string::npos) << message;
    }
  }
  std::stringstream edge(logWith("pixel_flow_x_integral_rad", "-3.2768"));  // int16's own minimum
  EXPECT_EQ(readLog(edge, "f.csv").size(), 2u);
}

TEST(SensorLog, SkipsBadRowsOnlyWhenAskedAndCountsThem) {
  std::stringstream strict(logWith("qual", "999"));
  EXPECT_THROW(readLog(strict, "f.csv"), LogError);
  std::stringstream lenient(logWith("qual", "999"));
  LogReadReport report;
  const SensorLog log = readLog(lenient, "f.csv", {true}, &report);
  EXPECT_EQ(log.size(), 1u);
  EXPECT_EQ(report.skipped_rows, 1);
  EXPECT_NE(report.first_skipped.find("f.csv:3: column 'qual'"), std::string::npos);
}

TEST(SensorLog, AccelerometerColumnsRoundTripAndAreOptional) {
  Readout a;
  a.t_us = 100000;
  a.imu_samples = 50;
  a.imu_dv_x_mps = loggedImuDv(0.012345678);
  a.imu_dv_z_mps = loggedImuDv(-0.98066);
  std::stringstream csv;
  writeLog(csv, {a});
  const SensorLog back = readLog(csv, "mem");
  EXPECT_EQ(back[0].imu_samples, 50);
  EXPECT_EQ(back[0].imu_dv_x_mps, a.imu_dv_x_mps);  // bit for bit: a replay scores the same values
  EXPECT_EQ(back[0].imu_dv_x_mps, 0.0123457);
  EXPECT_EQ(back[0].imu_dv_z_mps, a.imu_dv_z_mps);

  // A module without an accelerometer writes none of the columns: every row reads imu_samples 0.
  std::string text = csv.str();
  const std::string imu = ",imu_samples,imu_dv_x_mps,imu_dv_y_mps,imu_dv_z_mps";
  text.erase(text.find(imu), imu.size());
  for (int i = 0; i < 4; ++i) text.erase(text.rfind(','), text.find('\n', text.rfind(',')) - text.rfind(','));
  std::stringstream without(text);
  const SensorLog old = readLog(without, "old.csv");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].imu_samples, 0);
  EXPECT_EQ(old[0].imu_dv_x_mps, 0.0);

  // Some of them but not all is no module's log.
  std::string partial = csv.str();
  partial.replace(partial.find("imu_dv_y_mps"), 12, "something");
  std::stringstream broken(partial);
  try {
    readLog(broken, "p.csv");
    FAIL();
  } catch (const LogError& e) {
    EXPECT_STREQ(e.what(), "p.csv:1: header lacks column 'imu_dv_y_mps' (the imu_* columns come all together or not at all)");
  }
}

}  // namespace
}  // namespace tunnelsim::estimator
