#include <gtest/gtest.h>

#include <cmath>

#include "sim/module/gyro.hpp"
#include "sim/module/px4flow_board.hpp"
#include "sim/module/px4flow_gyro.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

/// The firmware's x_rate_sensor, y_rate_sensor and z_rate_sensor (chip axes) behind a read in
/// the flow's axes: flow x is chip y, flow y is −chip x.
struct ChipRates {
  float x, y, z;
};
ChipRates chipRates(const GyroRates& flow) { return {-flow.y, flow.x, flow.z}; }

// Pinned values: the Cortex-M4F build of the firmware's gyro.c (its own flags), run under QEMU;
// see docs/px4flow_emulation.md.

TEST(Px4FlowGyro, ScaleIsTheBuildsFloatAtEachRange) {
  EXPECT_EQ(px4flowGyroScale(250), test::floatFromBits(0x3920227a));  // 8.75 mdps in rad/s
  EXPECT_EQ(px4flowGyroScale(500), test::floatFromBits(0x39a0227a));
  EXPECT_EQ(px4flowGyroScale(2000), test::floatFromBits(0x3aa0227a));
}

TEST(Px4FlowGyro, ReadsAreTheBoardsArithmeticFromPowerUp) {
  // x rounds raw · scale once and reuses it; y and z fuse: the three axes part by an ulp.
  Px4FlowGyroRead gyro(250);
  struct Step {
    GyroRegisters chip;
    uint32_t x, y, z;
  };
  const Step steps[] = {
      {{1000, 1000, 1000}, 0x3e1c5daa, 0x3e1c5daa, 0x3e1c5daa},
      {{1000, 1000, 1000}, 0x3e1c59a9, 0x3e1c59aa, 0x3e1c59aa},
      {{1000, 1000, 1000}, 0x3e1c55a9, 0x3e1c55a9, 0x3e1c55a9},
      {{-12345, -12345, -12345}, 0xbff14c47, 0xbff14c47, 0xbff14c47},
      {{32767, -32768, 0}, 0x40a01e4c, 0xc0a01d35, 0x3915a3f8},
      {{7, 7, 7}, 0x3a3a72e8, 0x3ae06441, 0x3a9ece99},
  };
  for (const Step& s : steps) {
    const ChipRates r = chipRates(gyro.read(s.chip));
    EXPECT_EQ(r.x, test::floatFromBits(s.x)) << s.chip.x;
    EXPECT_EQ(r.y, test::floatFromBits(s.y)) << s.chip.y;
    EXPECT_EQ(r.z, test::floatFromBits(s.z)) << s.chip.z;
  }
}

TEST(Px4FlowGyro, TheOffsetFollowsTheRawRateWithATimeConstantOf10000Reads) {
  // A steady 1000 digits (8.75 dps) from power-up: after 10,000 reads (25 s at 400 Hz) what is
  // left of it is 0.9999^10000 = e^−1.
  Px4FlowGyroRead gyro(250);
  const float raw = 1000 * px4flowGyroScale(250);
  GyroRates r{};
  for (int k = 0; k < 10000; ++k) r = gyro.read({0, 1000, 0});
  EXPECT_NEAR(r.x / raw, std::pow(0.9999, 10000), 1e-4);
  EXPECT_NEAR(r.x / raw, std::exp(-1.0), 2e-4);
  // A board up long enough has learnt a constant bias to within a digit: the float average
  // stalls where gain · raw is under half an ulp of the offset (0.65 digit left of 1000).
  Px4FlowGyroRead settled(250);
  settled.settle({-300, 1000, 77}, 400000);
  const GyroRates rest = settled.read({-300, 1000, 77});
  for (float rate : {rest.x, rest.y, rest.z}) EXPECT_LT(std::fabs(rate), px4flowGyroScale(250));
}

TEST(Px4FlowGyro, ARebootForgetsTheLearntOffsets) {
  Px4FlowGyroRead learnt(250), fresh(250);
  learnt.settle({-300, 1000, 77}, 20000);
  learnt.reboot();
  const GyroRates a = learnt.read({-300, 1000, 77}), b = fresh.read({-300, 1000, 77});
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

TEST(Px4FlowGyro, FlowAxesAreChipYAndMinusChipX) {
  // The firmware's main loop: x_rate = y_rate_sensor, y_rate = −x_rate_sensor, z_rate = z_rate_sensor.
  const float scale = px4flowGyroScale(250) * (1 - Px4FlowGyroRead::kOffsetGain);
  Px4FlowGyroRead on_y(250);
  const GyroRates from_y = on_y.read({0, 100, 0});
  EXPECT_NEAR(from_y.x, 100 * scale, 1e-7);
  EXPECT_EQ(from_y.y, 0.0f);
  Px4FlowGyroRead on_x(250);
  const GyroRates from_x = on_x.read({100, 0, 0});
  EXPECT_EQ(from_x.x, 0.0f);
  EXPECT_NEAR(from_x.y, -100 * scale, 1e-7);
  Px4FlowGyroRead on_z(250);
  EXPECT_NEAR(on_z.read({0, 0, 100}).z, 100 * scale, 1e-7);
}

TEST(Px4FlowGyro, ARotationOfTheCameraReachesTheFlowInItsOwnAxes) {
  // The board's mounting (camera → chip) and the firmware's swap (chip → flow) undo each other:
  // a rotation about the camera's x is flow x, whatever the chip calls it.
  GyroOptions o;
  o.noise_rad_s = 0;
  Gyro chip(o, {}, 1);
  const GyroRegisters about_x = chip.read(0.0, {0.5, 0.0, 0.0});
  EXPECT_EQ(about_x.x, 0);
  EXPECT_EQ(about_x.y, 3274);  // 0.5 rad/s in 8.75 mdps digits
  for (const Eigen::Vector3d w : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, -0.7, 0), Eigen::Vector3d(0.2, 0.3, -1)}) {
    Px4FlowGyroRead firmware(o.range_dps);
    const GyroRates r = firmware.read(chip.read(0.0, w));
    const double digit = o.digit_rad_s();
    EXPECT_NEAR(r.x, w.x(), digit) << w.transpose();
    EXPECT_NEAR(r.y, w.y(), digit) << w.transpose();
    EXPECT_NEAR(r.z, w.z(), digit) << w.transpose();
  }
}

TEST(Px4FlowGyro, AcrossALostFrameTheBoardReadsTheGyroEarlyAndCompensatesOverBothIntervals) {
  // Frames at 2.5 and 7.5 ms; the DMA lost the one at 5 ms. The main loop read the gyro at its
  // top, soon after the 2.5 ms frame, and compute_flow's time step is the camera's interval
  // between the two images it compares (get_time_between_images): 5 ms.
  FlowOptions flow;
  flow.px4flow.gyro_compensation = true;
  Px4FlowBoard board(flow, GyroOptions{}, {});
  const cv::Mat frame = test::randomTexture(64, 64, 3);
  const GyroRegisters spin{-6548, 0, 0};  // chip −x: +1 rad/s about the flow's y
  board.onFrame(2500, frame, spin);
  EXPECT_EQ(board.gyroReadTime_us(7500), 2500 + flow.px4flow.gyro_read_after_frame_us);
  EXPECT_EQ(board.gyroReadTime_us(2600), 2600);  // never after the frame it waits for
  Px4FlowGyroRead reference(250);
  reference.read(spin);
  const GyroRates rates = reference.read(spin);
  const FlowOutput out = board.onFrame(7500, frame, spin);
  EXPECT_EQ(out.quality, 255);
  const float fpx = px4flowFocalLengthPx(flow.px4flow.focal_length_mm);
  EXPECT_NEAR(out.flow_x_px, 5000e-6f * fpx * rates.y, 1e-5);  // 3.33 px, not 2500 µs' 1.67
}

}  // namespace
}  // namespace tunnelsim::sim
