#include <gtest/gtest.h>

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
    EXPECT_STREQ(e.what(), "log.csv:3: t_us must increase (got 100 after 200)");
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
  std::stringstream csv;
  writeLog(csv, {Readout{}});
  std::string text = csv.str();
  text.replace(text.rfind(",0\n"), 3, ",x\n");
  std::stringstream bad(text);
  try {
    readLog(bad, "b.csv");
    FAIL();
  } catch (const LogError& e) {
    EXPECT_STREQ(e.what(), "b.csv:2: column 'range_raw_cm': expected a number, got 'x'");
  }
}

}  // namespace
}  // namespace tunnelsim::estimator
