// The ULog container: written and read back by the file's own definitions (nested formats,
// arrays, trailing padding left out, several instances of a topic), and every kind of bad file
// refused with its offset, never read past its end.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "estimator/ulog.hpp"

namespace tunnelsim::estimator {
namespace {

using ::testing::HasSubstr;

/// A small log as PX4 lays one out: a nested format, arrays, a padded topic in two instances.
std::string sampleLog(bool cut_padding = true) {
  std::ostringstream out;
  ULogWriter w(out, 1234567);
  w.info("sys_name", "TunnelSim");
  w.format("vec:float[3] xyz");
  w.format("flow:uint64_t timestamp;float[2] pixel_flow;vec gyro;uint8_t quality;uint8_t[3] _padding0");
  const uint16_t a = w.subscribe("flow", 0);
  const uint16_t b = w.subscribe("flow", 1);
  for (int k = 0; k < 3; ++k) {
    PackedBytes s;
    s.u64(1000 * k).f32(0.5f * k).f32(-0.25f).f32(1).f32(2).f32(3 + k).u8(static_cast<uint8_t>(200 + k));
    if (!cut_padding) s.pad(3);
    w.data(a, s.bytes());
    w.data(b, s.bytes());
  }
  return out.str();
}

std::string errorOf(const std::string& bytes) {
  try {
    readULog(bytes, "t.ulg");
  } catch (const LogError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ULog, ReadsBackWhatItWroteByTheFilesOwnDefinitions) {
  const ULogFile f = readULog(sampleLog(), "t.ulg");
  EXPECT_EQ(f.version, 1);
  EXPECT_EQ(f.start_us, 1234567u);
  EXPECT_EQ(f.info.at("sys_name"), "TunnelSim");
  ASSERT_EQ(f.topics.size(), 2u);
  const ULogTopic* flow = f.topic("flow", 1);
  ASSERT_NE(flow, nullptr);
  ASSERT_EQ(flow->samples.size(), 3u);
  EXPECT_EQ(flow->format->size, 8u + 8 + 12 + 1 + 3);
  EXPECT_EQ(flow->value(2, "timestamp"), 2000);
  EXPECT_EQ(flow->value(2, "pixel_flow[0]"), 1.0);
  EXPECT_EQ(flow->value(1, "pixel_flow[1]"), -0.25);
  EXPECT_EQ(flow->value(2, "quality"), 202);
  EXPECT_FALSE(flow->has("gyro"));       // a nested format is not a number
  EXPECT_FALSE(flow->has("pixel_flow[2]"));
  EXPECT_THROW(flow->value(0, "no_such"), LogError);
  EXPECT_EQ(readULog(sampleLog(false), "t.ulg").topic("flow")->value(1, "quality"), 201);
}

TEST(ULog, ReadsAFileWrittenByAnotherHand) {
  // Written field by field with Python's struct from the specification, not by ULogWriter
  // (the fuzz target's seed): info, a float parameter, a nested format, a trailing padding left
  // out, a logged string and a dropout.
  const ULogFile f = readULogFile(std::string(TUNNELSIM_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_ulog/sample.ulg");
  EXPECT_EQ(f.start_us, 1000u);
  EXPECT_EQ(f.info.at("sys_name"), "TunnelSim");
  EXPECT_EQ(f.parameters.at("MPC_XY_VEL"), 2.5);
  const ULogTopic* flow = f.topic("sensor_optical_flow");
  ASSERT_NE(flow, nullptr);
  ASSERT_EQ(flow->samples.size(), 4u);
  EXPECT_EQ(flow->value(3, "pixel_flow[0]"), double(0.03f));
  EXPECT_EQ(flow->value(2, "timestamp"), 200000);
  EXPECT_EQ(flow->value(1, "integration_timespan_us"), 100000);
  EXPECT_EQ(flow->value(3, "quality"), 153);
  EXPECT_EQ(f.logged, std::vector<std::string>{"hello"});
  EXPECT_EQ(f.dropouts, 1);
}

TEST(ULog, FieldsAreFoundByNameWhateverTheirOrder) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  w.format("flow:uint8_t quality;float[2] pixel_flow;uint64_t timestamp");
  const uint16_t id = w.subscribe("flow");
  w.data(id, PackedBytes().u8(202).f32(1.0f).f32(-0.25f).u64(2000).bytes());
  const ULogFile file = readULog(out.str(), "t.ulg");
  const ULogTopic* flow = file.topic("flow");
  ASSERT_NE(flow, nullptr);
  EXPECT_EQ(flow->value(0, "timestamp"), 2000);
  EXPECT_EQ(flow->value(0, "pixel_flow[0]"), 1.0);
  EXPECT_EQ(flow->value(0, "quality"), 202);
}

TEST(ULog, ATruncatedFileFailsAtItsOffsetWhereverItIsCut) {
  // Cut between two messages, a log is whole (a logger may stop there); cut anywhere else it
  // fails, naming the offset of the message cut short.
  const std::string whole = sampleLog();
  int whole_cuts = 0;
  for (size_t n = 0; n < whole.size(); ++n) {
    try {
      const ULogFile f = readULog(whole.substr(0, n), "t.ulg");
      ++whole_cuts;
      EXPECT_LE(f.topics.size(), 2u);
    } catch (const LogError& e) {
      EXPECT_THAT(e.what(), HasSubstr("t.ulg: offset ")) << n;
      EXPECT_THAT(e.what(), HasSubstr("truncated")) << n << ": " << e.what();
    }
  }
  EXPECT_EQ(whole_cuts, 12);  // after the header, and after each of the first 11 of its 12 messages
}

TEST(ULog, AWrongMagicIsNotAULog) {
  std::string bytes = sampleLog();
  bytes[1] = 'X';
  EXPECT_THAT(errorOf(bytes), HasSubstr("offset 0: not a ULog file"));
  EXPECT_FALSE(isULog(bytes));
  EXPECT_TRUE(isULog(sampleLog()));
}

/// A log of the header, flag bits and the messages `body` writes.
template <class F>
std::string logWith(F body) {
  std::ostringstream out;
  ULogWriter w(out, 0);
  body(w);
  return out.str();
}

TEST(ULog, ASampleWhoseSizeDisagreesWithItsFormatIsRefused) {
  const std::string shorter = logWith([](ULogWriter& w) {
    w.format("t:uint64_t timestamp;float x;uint8_t[4] _padding0");
    w.data(w.subscribe("t"), PackedBytes().u64(1).u16(0).bytes());
  });
  EXPECT_THAT(errorOf(shorter), HasSubstr("a 't' sample of 10 bytes, its format is 16 (12 without its trailing padding)"));
  const std::string longer = logWith([](ULogWriter& w) {
    w.format("t:uint64_t timestamp");
    w.data(w.subscribe("t"), PackedBytes().u64(1).u8(0).bytes());
  });
  EXPECT_THAT(errorOf(longer), HasSubstr("a 't' sample of 9 bytes, its format is 8"));
}

TEST(ULog, UnknownIdsFormatsAndFlagsAreRefused) {
  EXPECT_THAT(errorOf(logWith([](ULogWriter& w) { w.data(7, PackedBytes().u64(1).bytes()); })),
              HasSubstr("data for message id 7, which no subscription names"));
  EXPECT_THAT(errorOf(logWith([](ULogWriter& w) { w.subscribe("nothing"); })),
              HasSubstr("subscription to 'nothing', which no format defines"));
  EXPECT_THAT(errorOf(logWith([](ULogWriter& w) {
                w.format("t:uint64_t timestamp;mystery m");
                w.subscribe("t");
              })),
              HasSubstr("field 'm' has the type 'mystery', which no format defines"));
  EXPECT_THAT(errorOf(logWith([](ULogWriter& w) {
                w.format("a:b x");
                w.format("b:a y");
                w.subscribe("a");
              })),
              HasSubstr("contains itself"));
  std::string flagged = sampleLog();
  flagged[16 + 3 + 8] = 0x02;  // incompat_flags[0], a bit no version defines
  EXPECT_THAT(errorOf(flagged), HasSubstr("offset 16: incompatible flag bits 0x02"));
}

TEST(ULog, AHostileSizeIsCheckedAgainstTheFileNotAllocated) {
  // An array as long as a message can be, nested four deep: past any message's size.
  const std::string huge = logWith([](ULogWriter& w) {
    w.format("a:uint8_t[65535] x");
    w.format("b:a[2] y");
    w.subscribe("b");
  });
  EXPECT_THAT(errorOf(huge), HasSubstr("format 'b' is 131070 bytes or more: no message can carry it"));
  EXPECT_THAT(errorOf(logWith([](ULogWriter& w) { w.format("a:uint8_t[99999999999] x"); w.subscribe("a"); })),
              HasSubstr("has the array type 'uint8_t[99999999999]'"));
  // A message header claiming 65535 bytes with 10 left.
  std::string claim = sampleLog();
  claim += std::string("\xff\xff" "D", 3) + std::string(10, '\0');
  EXPECT_THAT(errorOf(claim), HasSubstr("truncated: a 'D' message of 65535 bytes, 10 are left"));
}

}  // namespace
}  // namespace tunnelsim::estimator
