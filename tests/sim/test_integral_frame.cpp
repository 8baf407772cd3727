#include <gtest/gtest.h>

#include <cmath>

#include "sim/module/px4flow_i2c.hpp"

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

TEST(IntegralFrame, GyroIntegralFusesTheMultiplyAddAsTheFirmwareBuildDoes) {
  // arm-none-eabi-gcc -O3 -mfpu=fpv4-sp-d16 compiles `acc += rate * dt * 0.001f` to VMUL +
  // VFMA. Find a rate whose fused and unfused sums differ in float after 40 frames, and check
  // the accumulator follows the fused one (to the LSB the int16 keeps).
  for (float rate = 0.1234f; rate < 2.0f; rate += 0.0173f) {
    float fused = 0, unfused = 0;
    for (int k = 0; k < 40; ++k) {
      fused = std::fma(rate * 2500.0f, 0.001f, fused);
      volatile float product = rate * 2500.0f * 0.001f;  // rounded before the add
      unfused = unfused + product;
    }
    if (armFloatToInt16(fused * 10.0f) == armFloatToInt16(unfused * 10.0f)) continue;
    IntegralAccumulator acc;
    for (int k = 1; k <= 40; ++k) acc.onFrame(2500 * k, {0.0f, 0.0f, 255}, {0.0f, 0.0f, rate});
    EXPECT_EQ(acc.read().gyro_z_rate_integral, armFloatToInt16(fused * 10.0f)) << "rate " << rate;
    return;
  }
  GTEST_SKIP() << "no rate in the sweep separates fused from unfused";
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
