#include <gtest/gtest.h>

#include <cmath>

#include "sim/module/px4flow_i2c.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

constexpr float kFocalPx = 16.0f / 24.0f * 1000.0f;

TEST(IntegralFrame, SwapsAxesAndNegatesX) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {0.0f, 6.6666667f, 255}, {});  // flow_y → x integral
  acc.onFrame(5000, {-6.6666667f, 0.0f, 255}, {});  // −flow_x → y integral
  const I2cIntegralFrame f = acc.read();
  EXPECT_EQ(f.frame_count_since_last_readout, 2);
  EXPECT_NEAR(f.pixel_flow_x_integral, 100, 1);
  EXPECT_NEAR(f.pixel_flow_y_integral, 100, 1);
}

TEST(IntegralFrame, QuantisesRadTimes10000TruncatingTowardZero) {
  // 0.1 px is 1.5e-4 rad = 1.5 in rad×10000: the firmware truncates to 1, and −1.5 to −1.
  IntegralAccumulator acc;
  acc.onFrame(2500, {-0.1f, 0.1f, 255}, {});
  I2cIntegralFrame f = acc.read();
  EXPECT_EQ(f.pixel_flow_x_integral, 1);
  EXPECT_EQ(f.pixel_flow_y_integral, 1);
  acc.onFrame(5000, {0.1f, -0.1f, 255}, {});
  f = acc.read();
  EXPECT_EQ(f.pixel_flow_x_integral, -1);
  EXPECT_EQ(f.pixel_flow_y_integral, -1);
}

TEST(IntegralFrame, AccumulatesMilliradiansAndScalesByTenAsTheFirmwareDoes) {
  // −8 px in x is +0.012 rad about y. The firmware: 8·1000/f = 12.0f mrad, × 10 = 120. Radians
  // × 10⁴ in float would give 8/f·10⁴ = 119.99999 and truncate to 119.
  IntegralAccumulator acc;
  acc.onFrame(2500, {-8.0f, 0.0f, 255}, {});
  EXPECT_EQ(acc.read().pixel_flow_y_integral, 120);
  EXPECT_EQ(armFloatToInt16(8.0f / kFocalPx * 10000.0f), 119);  // the other way, for the record
}

// The cases below are the Cortex-M4F build of the firmware's i2c.c (its own flags), run under
// QEMU: see docs/px4flow_emulation.md. Each separates the board's arithmetic from the source's.

TEST(IntegralFrame, GyroIntegralIsOneFusedMultiplyAddOfRateAndTheIntervalInMilliseconds) {
  // The build computes `acc += rate * dt * 0.001f` as fma(float(dt), rate · 0.001f, acc): one
  // quality-255 frame after a fresh accumulator, then a read. Rounding rate · dt first (the
  // source's order) gives 56, −62 and 130.
  struct Case {
    uint32_t rate_bits;
    uint32_t dt_us;
    int16_t integral;
  };
  for (const Case c : {Case{0x400f5c28, 2500, 55}, Case{0xbfea2576, 3444, -63}, Case{0x4014186c, 5618, 129}}) {
    IntegralAccumulator acc;
    acc.onFrame(c.dt_us, {0.0f, 0.0f, 255}, {0.0f, test::floatFromBits(c.rate_bits), 0.0f});
    EXPECT_EQ(acc.read().gyro_y_rate_integral, c.integral) << std::hex << c.rate_bits << std::dec << ", " << c.dt_us;
  }
}

TEST(IntegralFrame, FlowIntegralUsesTheFocalLengthInPixelsAsTheBuildRoundsIt) {
  // 25 mm is 1041.66675 px on the board (1041.66663 rounded once): 0.3125 px is 2.9999998 in
  // mrad × 10, truncated to 2 (3 with the once-rounded focal length). 2.8 mm likewise: 5, not 6.
  IntegralAccumulator long_lens(25.0f);
  long_lens.onFrame(2500, {0.0f, 0.3125f, 255}, {});
  EXPECT_EQ(long_lens.read().pixel_flow_x_integral, 2);
  IntegralAccumulator wide_lens(2.8f);
  wide_lens.onFrame(2500, {0.0f, test::floatFromBits(0x3d8f5c29), 255}, {});  // 0.07 px
  EXPECT_EQ(wide_lens.read().pixel_flow_x_integral, 5);
}

TEST(IntegralFrame, ArmConversionWrapsPastInt16) {
  EXPECT_EQ(armFloatToInt16(1.9f), 1);
  EXPECT_EQ(armFloatToInt16(-1.9f), -1);
  EXPECT_EQ(armFloatToInt16(32767.5f), 32767);
  EXPECT_EQ(armFloatToInt16(40000.0f), int16_t(40000 - 65536));
  EXPECT_EQ(armFloatToInt16(1e12f), -1);  // saturates to INT32_MAX, low half 0xFFFF
}

TEST(IntegralFrame, QualityZeroFramesAreLeftOutOfSumsAndTimespan) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {1.0f, 0.0f, 255}, {0.0f, 0.0f, 1.0f});
  acc.onFrame(5000, {5.0f, 5.0f, 0}, {0.0f, 0.0f, 1.0f});  // invalid: ignored
  acc.onFrame(7500, {1.0f, 0.0f, 153}, {0.0f, 0.0f, 1.0f});
  const I2cIntegralFrame f = acc.read();
  EXPECT_EQ(f.frame_count_since_last_readout, 2);
  // Only the valid frames' own intervals count: 2500 (from boot) + 2500.
  EXPECT_EQ(f.integration_timespan, 5000u);
  EXPECT_EQ(f.pixel_flow_x_integral, 0);
  EXPECT_EQ(f.pixel_flow_y_integral, -30);  // −2 px: 2·1000/f = 3.0 mrad, × 10
  EXPECT_EQ(f.gyro_z_rate_integral, 50);  // 1 rad/s × 5 ms
  EXPECT_EQ(f.qual, (255 + 153) / 2);     // integer mean over valid frames only
}

TEST(IntegralFrame, NoValidFrameReportsQualityZero) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {3.0f, 3.0f, 0}, {});
  const I2cIntegralFrame f = acc.read();
  EXPECT_EQ(f.frame_count_since_last_readout, 0);
  EXPECT_EQ(f.qual, 0);
  EXPECT_EQ(f.integration_timespan, 0u);
}

TEST(IntegralFrame, FirstValidFrameSpanCountsFromTheLastFrameNotTheRead) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {1.0f, 0.0f, 255}, {});
  acc.read();
  acc.onFrame(5000, {0.0f, 0.0f, 0}, {});  // resets, then is invalid
  acc.onFrame(7500, {1.0f, 0.0f, 255}, {});
  EXPECT_EQ(acc.read().integration_timespan, 2500u);
}

TEST(IntegralFrame, ReadResetsAtTheNextFrameNotBefore) {
  IntegralAccumulator acc;
  acc.onFrame(2500, {1.0f, 0.0f, 255}, {});
  const I2cIntegralFrame first = acc.read();
  const I2cIntegralFrame again = acc.read();  // no camera frame in between: same buffer
  EXPECT_EQ(again.frame_count_since_last_readout, first.frame_count_since_last_readout);
  EXPECT_EQ(again.pixel_flow_y_integral, first.pixel_flow_y_integral);
  acc.onFrame(5000, {1.0f, 0.0f, 255}, {});
  EXPECT_EQ(acc.read().frame_count_since_last_readout, 1);
}

TEST(IntegralFrame, QualitySumIsUint16AndWrapsOnSlowReadout) {
  // 300 frames of quality 255 between reads (a 1.3 Hz readout): 76500 wraps to 10964 in the
  // firmware's uint16_t accumulator, so the reported mean is 10964 / 300 = 36.
  IntegralAccumulator acc;
  for (int k = 1; k <= 300; ++k) acc.onFrame(2500 * k, {0.5f, 0.0f, 255}, {});
  const I2cIntegralFrame f = acc.read();
  EXPECT_EQ(f.frame_count_since_last_readout, 300);
  EXPECT_EQ(f.qual, 36);
}

TEST(IntegralFrame, ToReadoutConvertsToSi) {
  I2cIntegralFrame f;
  f.pixel_flow_x_integral = -123;
  f.gyro_y_rate_integral = 45;
  f.ground_distance = 1500;
  f.gyro_temperature = 2512;
  f.qual = 214;
  const estimator::Readout r = toReadout(f, 700000, 187);
  EXPECT_DOUBLE_EQ(r.pixel_flow_x_integral_rad, -0.0123);
  EXPECT_DOUBLE_EQ(r.gyro_y_rate_integral_rad, 0.0045);
  EXPECT_DOUBLE_EQ(r.ground_distance_m, 1.5);
  EXPECT_DOUBLE_EQ(r.gyro_temperature_degc, 25.12);
  EXPECT_EQ(r.quality, 214);
  EXPECT_EQ(r.t_us, 700000);
  EXPECT_EQ(r.range_raw_cm, 187);
}

}  // namespace
}  // namespace tunnelsim::sim
