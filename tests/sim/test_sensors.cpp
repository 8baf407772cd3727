#include <gtest/gtest.h>

#include <cmath>

#include "sim/module/camera_sensor.hpp"
#include "sim/module/lidar.hpp"
#include "sim/random.hpp"

namespace tunnelsim::sim {
namespace {

TEST(LidarLite, CalibrationOfTheModuleRecoversTheRange) {
  LidarOptions o;
  o.noise_m = 0.0;
  LidarLite lidar(o, 1);
  for (double r : {0.3, 1.0, 1.87, 3.55, 12.0}) {
    const int raw = lidar.measure(0.0, r);
    // r = 1.07·raw − 100 (cm), within the 1 cm resolution times the scale.
    EXPECT_NEAR((1.07 * raw - 100) / 100.0, r, 0.0107 / 2 + 1e-9) << r;
  }
}

TEST(LidarLite, NoReturnOutsideItsRange) {
  LidarLite lidar({}, 1);
  EXPECT_EQ(lidar.measure(0.0, 0.01), 0);
  EXPECT_EQ(lidar.measure(0.0, 45.0), 0);
  EXPECT_EQ(lidar.measure(0.0, std::numeric_limits<double>::infinity()), 0);
}

TEST(LidarLite, NoiseHasTheConfiguredSpread) {
  LidarOptions o;
  o.noise_m = 0.05;
  LidarLite lidar(o, 42);
  double sum = 0, sum_sq = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double r = (1.07 * lidar.measure(0.0, 2.0) - 100) / 100.0;
    sum += r;
    sum_sq += r * r;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.005);
  EXPECT_NEAR(sd, 0.05, 0.005);
}

TEST(StreamSeed, NamedStreamsDifferAndRepeat) {
  EXPECT_EQ(streamSeed(1, "lidar"), streamSeed(1, "lidar"));
  EXPECT_NE(streamSeed(1, "lidar"), streamSeed(1, "gyro"));
  EXPECT_NE(streamSeed(1, "lidar"), streamSeed(2, "lidar"));
}

TEST(CameraSensor, GeometryOfThePx4FlowWindow) {
  const CameraSensor cam({});
  EXPECT_NEAR(cam.binnedFocalPx(), 666.6667, 1e-3);
  EXPECT_EQ(cam.binnedSide(), 64);
  EXPECT_NEAR(cam.nativeIntrinsics().fx, 2666.667, 1e-2);
  EXPECT_EQ(cam.framePeriod_us(), 2500);
}

TEST(CameraSensor, MeanLevelFollowsTheModelAndSaturates) {
  CameraOptions o;
  o.read_noise_e = 0;
  o.dark_current_e_per_s = 0;
  o.auto_exposure.aec = o.auto_exposure.agc = false;
  CameraSensor cam(o);
  cv::RNG rng(3);
  const double radiance = 100.0 * 4 / (o.conversion_gain_dn_per_e * cam.electronsPerRadiance());
  const cv::Mat frame = cam.capture(cv::Mat(256, 256, CV_32F, cv::Scalar(radiance)), rng);
  EXPECT_EQ(cam.expectedDn8(radiance), 100.0);
  EXPECT_NEAR(cv::mean(frame)[0], 100.0, 0.6);
  const cv::Mat bright = cam.capture(cv::Mat(256, 256, CV_32F, cv::Scalar(1e3 * radiance)), rng);
  EXPECT_EQ(cv::mean(bright)[0], 255.0);
  const cv::Mat dark = cam.capture(cv::Mat(256, 256, CV_32F, cv::Scalar(0.0)), rng);
  EXPECT_LT(cv::mean(dark)[0], 1.0);
}

TEST(CameraSensor, SameGeneratorStateGivesTheSameFrame) {
  CameraOptions o;
  o.auto_exposure.aec = o.auto_exposure.agc = false;
  CameraSensor cam(o);
  const cv::Mat radiance(256, 256, CV_32F, cv::Scalar(0.1));
  cv::RNG a(9), b(9);
  const cv::Mat fa = cam.capture(radiance, a), fb = cam.capture(radiance, b);
  EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa, cam.capture(radiance, a), cv::NORM_INF), 0.0);  // the stream moves on
}

}  // namespace
}  // namespace tunnelsim::sim
