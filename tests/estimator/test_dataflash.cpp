// ArduPilot's DataFlash container: a log from an independent writer (Python's struct, from the
// format's description) read by its own FMTs, every format character decoded with the factor
// ArduPilot bakes into it, units and instances from FMTU, and every kind of bad file refused
// with its offset.

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "estimator/autopilot_log.hpp"
#include "estimator/dataflash.hpp"

namespace tunnelsim::estimator {
namespace {

using ::testing::HasSubstr;

const std::string kSample = std::string(TUNNELSIM_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_dataflash/sample.bin";

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string errorOf(const std::string& bytes) {
  try {
    readDataFlash(bytes, "t.bin");
  } catch (const LogError& e) {
    return e.what();
  }
  return "no error";
}

/// FMT's own definition, and one type of the caller's.
std::string withFormat(uint8_t type, const std::string& name, const std::string& format, const std::string& columns) {
  std::ostringstream out;
  DataFlashWriter w(out);
  w.format(type, name, format, columns);
  return out.str();
}

/// An FMT message written by hand, its length field given.
std::string fmtMessage(uint8_t type, uint8_t length, const std::string& name, const std::string& format, const std::string& columns) {
  return std::string("\xA3\x95\x80", 3) + PackedBytes().u8(type).u8(length).text(name, 4).text(format, 16).text(columns, 64).bytes();
}

TEST(DataFlash, ALogFromAnIndependentWriterReadsByItsOwnFormats) {
  const DataFlashFile f = readDataFlashFile(kSample);
  const DataFlashMessages* of = f.find("OF");
  const DataFlashMessages* rfnd = f.find("RFND");
  ASSERT_TRUE(of && rfnd);
  ASSERT_EQ(of->payloads.size(), 3u);
  EXPECT_EQ(of->value(1, "TimeUS"), 200000);
  EXPECT_EQ(of->value(2, "Qual"), 202);
  EXPECT_EQ(of->value(2, "flowX"), 0.5);
  EXPECT_EQ(of->value(0, "flowY"), -0.125);
  EXPECT_DOUBLE_EQ(rfnd->value(1, "Dist"), 1.51);  // 'C': centimetres in a uint16, times 0.01
  EXPECT_EQ(rfnd->format->instance_column, 1);     // FMTU's '#'
  EXPECT_EQ(rfnd->format->units, "s#m--");
  EXPECT_EQ(f.units.at('m'), "m");
  EXPECT_EQ(f.multipliers.at('B'), 1e-2);
  EXPECT_FALSE(of->has("Nope"));
  EXPECT_THROW(of->value(0, "Nope"), LogError);
}

TEST(DataFlash, EveryFormatCharacterReadsBackWithItsFactor) {
  std::ostringstream out;
  DataFlashWriter w(out);
  w.format(10, "NUM", "bBhHiIfdqQcCeELM", "b,B,h,H,i,I,f,d,q,Q,c,C,e,E,L,M");
  w.format(11, "TXT", "QnNZg", "TimeUS,n,N,Z,g");
  w.write(10, PackedBytes().i8(-5).u8(250).i16(-300).u16(60000).i32(-70000).u32(4000000000u).f32(0.5f).f64(0.1)
                  .i64(-(int64_t(1) << 40)).u64(uint64_t(1) << 60).i16(-1234).u16(4321).i32(-123456).u32(654321)
                  .i32(-351234567).u8(3).bytes());
  w.write(11, PackedBytes().u64(7).text("OF", 4).text("ArduCopter", 16).text("a note", 64).u16(0xC100).bytes());
  const DataFlashFile f = readDataFlash(out.str(), "all.bin");
  const DataFlashMessages& m = *f.find("NUM");
  const DataFlashMessages& t = *f.find("TXT");
  const std::vector<std::pair<std::string, double>> expected = {
      {"b", -5}, {"B", 250}, {"h", -300}, {"H", 60000}, {"i", -70000}, {"I", 4e9}, {"f", 0.5}, {"d", 0.1},
      {"q", -1099511627776.0}, {"Q", 1152921504606846976.0}, {"c", -12.34}, {"C", 43.21}, {"e", -1234.56},
      {"E", 6543.21}, {"L", -35.1234567}, {"M", 3}};
  for (const auto& [column, value] : expected) EXPECT_DOUBLE_EQ(m.value(0, column), value) << column;
  EXPECT_EQ(t.value(0, "g"), -2.5);  // half precision
  EXPECT_EQ(t.text(0, "n"), "OF");
  EXPECT_EQ(t.text(0, "N"), "ArduCopter");
  EXPECT_EQ(t.text(0, "Z"), "a note");
  EXPECT_FALSE(t.has("Z"));  // text is not a number
}

TEST(DataFlash, EveryKindOfBadFileIsRefusedWithItsOffset) {
  const std::string good = bytesOf(kSample);
  EXPECT_THAT(errorOf("ULog\x01\x12\x35"), HasSubstr("t.bin: offset 0: not a DataFlash log"));
  EXPECT_THAT(errorOf(good.substr(0, good.size() - 5)),
              HasSubstr(fmt::format("offset {}: truncated: a message of type 105 is 28 bytes, 23 are left", good.size() - 28)));
  EXPECT_THAT(errorOf(good + "xyz"), HasSubstr(fmt::format("offset {}: expected a message header A3 95, found 78 79", good.size())));
  EXPECT_THAT(errorOf(good + std::string("\xA3\x95\xC8", 3)),
              HasSubstr(fmt::format("offset {}: a message of type 200, which no FMT defines", good.size())));
  std::ostringstream fmt_only;
  DataFlashWriter{fmt_only};
  const std::string own = fmt_only.str();  // FMT's own definition alone
  EXPECT_THAT(errorOf(own + fmtMessage(105, 20, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY")),
              HasSubstr("offset 89: FMT for 'OF' says 20 bytes, its format 'QBffff' makes 28"));
  EXPECT_THAT(errorOf(own + fmtMessage(105, 12, "OF", "QX", "TimeUS,What")),
              HasSubstr("FMT for 'OF': format character 'X' is not one ArduPilot defines"));
  EXPECT_THAT(errorOf(own + fmtMessage(105, 12, "OF", "Qf", "TimeUS")), HasSubstr("2 format characters 'Qf' but 1 columns"));
  EXPECT_THAT(errorOf(fmtMessage(105, 28, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY")),
              HasSubstr("offset 0: the first FMT must define FMT itself"));
  EXPECT_THAT(errorOf(own + fmtMessage(105, 28, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY") +
                      fmtMessage(105, 15, "OF", "Qf", "TimeUS,flowX")),
              HasSubstr("offset 178: type 105 defined again differently"));
}

TEST(DataFlash, WhatTheWriterCannotWriteItRefuses) {
  std::ostringstream out;
  DataFlashWriter w(out);
  w.format(10, "A", "Qf", "TimeUS,x");
  EXPECT_THROW(w.write(10, PackedBytes().u64(1).bytes()), std::invalid_argument);
  EXPECT_THROW(w.write(11, ""), std::invalid_argument);
  EXPECT_THROW(w.format(12, "B", "Qx", "TimeUS,x"), std::invalid_argument);
  EXPECT_THROW(w.format(13, "C", std::string(17, 'f'), "a"), std::invalid_argument);  // FMT holds 16 characters
}

TEST(DataFlash, TheSampleAsReadouts) {
  const SensorLog log = fromDataFlash(readDataFlashFile(kSample));
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[1].integration_timespan_us, 100000u);
  EXPECT_DOUBLE_EQ(log[1].pixel_flow_x_integral_rad, 0.25 * 0.1);   // rad/s times the interval
  EXPECT_DOUBLE_EQ(log[0].pixel_flow_y_integral_rad, -0.125 * 0.1);  // the first takes the next interval
  EXPECT_DOUBLE_EQ(log[0].gyro_x_rate_integral_rad, 0.0625 * 0.1);
  EXPECT_EQ(log[1].quality, 201);
  EXPECT_DOUBLE_EQ(log[1].range_m, double(uint16_t(151)) * 1e-2);
  EXPECT_EQ(log[0].imu_samples, 0);  // nothing before the first row
  EXPECT_EQ(log[1].imu_samples, 2);
  EXPECT_NEAR(log[1].imu_dv_x_mps, 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(log[1].imu_dv_z_mps, -9.8 * 0.1, 1e-6);
}

TEST(DataFlash, SitlsSimOrAGpsFixIsTheGroundTruthsPathLength) {
  // 10 m due north at 51.5°, 0.5 m/s, logged at 10 Hz in 1e-7 degrees: a degree of latitude
  // there is 111,257.8 m (the meridian arc's series 111132.954 − 559.822 cos 2φ + 1.175 cos 4φ).
  const double per_degree = 111132.954 - 559.822 * std::cos(2 * 51.5 * M_PI / 180) + 1.175 * std::cos(4 * 51.5 * M_PI / 180);
  for (const bool sitl : {true, false}) {
    std::ostringstream out;
    DataFlashWriter w(out);
    w.format(105, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY");
    if (sitl) w.format(81, "SIM", "QccCfLLffff", "TimeUS,Roll,Pitch,Yaw,Alt,Lat,Lng,Q1,Q2,Q3,Q4");
    else w.format(82, "GPS", "QBBIHBLLf", "TimeUS,I,Status,GMS,GWk,NSats,Lat,Lng,Alt");
    for (int k = 0; k <= 200; ++k) {
      const uint64_t t = 100000ull * k + 1000000;
      const int32_t lat = int32_t(std::lround((51.5 + 0.05 * k / per_degree) * 1e7)), lng = int32_t(-1234567);
      if (sitl) {
        w.write(81, PackedBytes().u64(t).i16(0).i16(0).u16(0).f32(12).i32(lat).i32(lng).f32(1).f32(0).f32(0).f32(0).bytes());
      } else {
        const uint8_t status = k == 100 ? 1 : 3;  // one sample without a fix, far off: left out
        w.write(82, PackedBytes().u64(t).u8(0).u8(status).u32(0).u16(0).u8(9).i32(k == 100 ? lat + 900000 : lat).i32(lng).f32(12).bytes());
      }
      w.write(105, PackedBytes().u64(t).u8(200).f32(0).f32(0).f32(0).f32(0).bytes());
    }
    const auto truth = groundTruthFromDataFlash(readDataFlash(out.str(), "truth.bin"));
    ASSERT_TRUE(truth.has_value()) << sitl;
    EXPECT_NEAR(truth->distance_m.back(), 10.0, 0.02) << sitl;  // positions in steps of 1.1 cm
    EXPECT_EQ(truth->t_us.front(), 1000000);
    EXPECT_EQ(truth->t_us.back(), 21000000);
  }
}

TEST(DataFlash, ALogWithoutFlowNamesTheFile) {
  try {
    fromDataFlash(readDataFlash(withFormat(106, "RFND", "QBfBBb", "TimeUS,Instance,Dist,Stat,Orient,Quality"), "noflow.bin"));
    FAIL() << "no error";
  } catch (const LogError& e) {
    EXPECT_THAT(e.what(), HasSubstr("noflow.bin: no flow messages: a DataFlash log needs OF"));
  }
}

}  // namespace
}  // namespace tunnelsim::estimator
