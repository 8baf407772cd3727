#include <gtest/gtest.h>

#include <cmath>

#include "sim/module/camera_sensor.hpp"
#include "sim/module/imu.hpp"
#include "sim/module/lidar.hpp"
#include "sim/random.hpp"
#include "sim/world/trajectory.hpp"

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

/// The sewer's used water (scenes/dtss_sewer.yaml) at 905 nm, `range_m` away at `incidence_deg`.
LidarTarget water(double range_m, double incidence_deg) {
  return {range_m, std::cos(incidence_deg * M_PI / 180), 0.003, 0.02, 0.08};
}

double noReturnShare(LidarLite& lidar, const LidarTarget& target) {
  int zeros = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) zeros += lidar.measure(i * 0.02, target) == 0;
  return double(zeros) / n;
}

double predictedNoReturn(const LidarTarget& t) { return LidarLite::noReturnProbability(t, 40.0); }

TEST(LidarLite, WaterReturnsSquareOnAndDropsObliquePulsesAsItsGlintsFade) {
  LidarLite lidar({}, 1, {}, 2, 3);
  // Square on, the ripples' facets mirror the pulse straight back: almost every one returns.
  EXPECT_LT(noReturnShare(lidar, water(3.0, 0.0)), 0.005);
  EXPECT_NEAR(noReturnShare(lidar, water(3.0, 0.0)), predictedNoReturn(water(3.0, 0.0)), 0.002);
  // At 30° and 3 m the few glints that still face the lidar carry it, or not.
  const double predicted = predictedNoReturn(water(3.0, 30.0));
  EXPECT_GT(predicted, 0.5);
  EXPECT_NEAR(noReturnShare(lidar, water(3.0, 30.0)), predicted, 0.015);
  // A matt, light liner at the same angle returns every pulse.
  EXPECT_EQ(noReturnShare(lidar, {3.0, std::cos(M_PI / 6), 0.45, 0.044, 0.25}), 0.0);
}

TEST(LidarLite, AnEchoFromUnderTheWaterMergesWithTheSurfacesAtTheirSignalWeightedRange) {
  // A matt surface (no glints: the echo is steady) over an invert seen through the water.
  LidarOptions o;
  o.noise_m = 0.0;
  LidarLite lidar(o, 1);
  LidarTarget t{2.0, 1.0, 0.02, 0.0, 0.3};
  t.beneath = {0.5, 2.1, 2.2, 1.0, 0.3};
  LidarTarget surface = t;
  surface.beneath = {};
  const double s_surface = LidarLite::meanSignal(surface, o.max_range_m), s_under = LidarLite::beneathSignal(t, o.max_range_m);
  ASSERT_GT(s_under, s_surface);  // the invert outshines the water's volume
  lidar.measure(0.0, t);
  EXPECT_NEAR(lidar.lastEchoRange(), (s_surface * 2.0 + s_under * 2.2) / (s_surface + s_under), 1e-12);
  EXPECT_DOUBLE_EQ(s_under, LidarLite::meanSignal({2.1, 1.0, 0.3 * 0.5, 0.0, 0.3}, o.max_range_m));
  // Too weak together: no return; the water's transmission is the Fresnel loss both ways
  // and e^(−2·a·path).
  t.range_m = 35.0, t.beneath.apparent_range_m = 35.1;
  EXPECT_EQ(lidar.measure(0.02, t), 0);
  const double fresnel = 1 - 0.02006;  // (0.33/2.33)² at normal incidence
  EXPECT_NEAR(LidarLite::twoWayTransmission(1.0, 1.33, 0.3, 2.0), fresnel * fresnel * std::exp(-1.2), 1e-4);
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
  // Linear to full scale, no knee: the firmware's HDR write reaches context B only
  // (docs/px4flow_emulation.md).
  for (int dn : {25, 150, 200, 250, 254}) EXPECT_NEAR(cam.expectedDn8(radiance * dn / 100.0), dn, 1.0) << dn;
}

TEST(CameraSensor, CompandingKeepsTwelveBitsForDarkSignalsAndCompressesBrightOnes) {
  // The four segments, one to eight 12-bit codes a step, meeting without a gap.
  EXPECT_EQ(adcCompand(0), 0);
  EXPECT_EQ(adcCompand(255), 255);
  EXPECT_EQ(adcCompand(256), 256);
  EXPECT_EQ(adcCompand(767), 511);
  EXPECT_EQ(adcCompand(768), 512);
  EXPECT_EQ(adcCompand(1791), 767);
  EXPECT_EQ(adcCompand(1792), 768);
  EXPECT_EQ(adcCompand(3839), 1023);
  EXPECT_EQ(adcCompand(4095), 1023);
  for (int c = 1; c < 4096; ++c) ASSERT_GE(adcCompand(c), adcCompand(c - 1)) << c;

  CameraOptions o;
  o.read_noise_e = 0;
  o.dark_current_e_per_s = 0;
  o.auto_exposure.aec = o.auto_exposure.agc = false;
  CameraOptions c = o;
  c.adc_companding = true;
  const CameraSensor linear(o), companded(c);
  // A dark signal, 10 of 1023 linear codes (2.5 of the firmware's 8 bits): four times the
  // output, 40 of 1023 (10 in 8 bits) ...
  const double dark = 10.0 / (o.conversion_gain_dn_per_e * linear.electronsPerRadiance());
  EXPECT_EQ(linear.expectedDn8(dark), 2.0);
  EXPECT_EQ(companded.expectedDn8(dark), 10.0);
  // ... a bright one compressed: 640 of 1023 linear (160 in 8 bits) is 12-bit 2560, the fourth
  // segment: 768 + (2560 − 1792) / 8 = 864 of 1023, 216 in 8 bits; full scale still 255.
  EXPECT_EQ(linear.expectedDn8(64 * dark), 160.0);
  EXPECT_EQ(companded.expectedDn8(64 * dark), 216.0);
  EXPECT_EQ(companded.expectedDn8(1e3 * dark), 255.0);
  // The noisy frame follows the same curve.
  cv::RNG rng(3);
  CameraSensor camera(c);
  const cv::Mat frame = camera.capture(cv::Mat(256, 256, CV_32F, cv::Scalar(64 * dark)), rng);
  EXPECT_NEAR(cv::mean(frame)[0], 216.0, 1.0);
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


TEST(Accelerometer, ReadsTheSpecificForceWithItsBiasNoiseAndQuantisation) {
  ImuOptions o;
  o.vibration_mps2 = 0;
  Accelerometer ideal = [&] {
    ImuOptions clean = o;
    clean.noise_density_mps2_rt_hz = clean.bias_sigma_mps2 = clean.bias_walk_mps2_rt_s = clean.scale_error_sigma = 0;
    return Accelerometer(clean, 1);
  }();
  const Eigen::Vector3d f(0.3, -0.2, kGravity_mps2);
  const Eigen::Vector3d read = ideal.sample(0.002, f);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(read[i], f[i], o.lsb_mps2() / 2 + 1e-12);
    EXPECT_NEAR(std::remainder(read[i], o.lsb_mps2()), 0.0, 1e-12);  // a whole number of LSB
  }
  // The noisy part: the mean over 10,000 samples is f + its turn-on bias (σ 0.1 m/s²), the spread
  // is the noise density over the filter's bandwidth.
  Accelerometer real(o, 7);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  const int n = 10000;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d s = real.sample(k * 0.002, f) - f;
    sum += s;
    sq += s.cwiseProduct(s);
  }
  const Eigen::Vector3d mean = sum / n;
  const double sigma = o.noise_density_mps2_rt_hz * std::sqrt(o.bandwidth_hz);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(mean[i]), 4 * o.bias_sigma_mps2 + 0.03 * std::abs(f[i]));
    EXPECT_NEAR(std::sqrt(sq[i] / n - mean[i] * mean[i]), sigma, 0.2 * sigma);
  }
  EXPECT_NE(mean[0], mean[1]);  // each axis its own bias
}

TEST(Accelerometer, ClipsAtItsFullScale) {
  ImuOptions o;
  o.range_g = 2;
  Accelerometer a(o, 1);
  EXPECT_NEAR(a.sample(0.002, Eigen::Vector3d(100, -100, 0))[0], 32767 * o.lsb_mps2(), 1e-12);
  EXPECT_NEAR(a.sample(0.004, Eigen::Vector3d(100, -100, 0))[1], -32768 * o.lsb_mps2(), 1e-12);
}

TEST(Accelerometer, TrajectorySpecificForceIsGravityAtRestAndTheAccelerationInMotion) {
  TrajectoryOptions o;
  o.profile = SpeedProfile::Trapezoid;
  o.speed_mps = 1.0;
  o.accel_mps2 = 0.5;
  o.facing = Facing::Floor;
  const Walk floor(o, Eigen::Vector3d::Zero());
  // Accelerating along the tunnel (camera x); the floor-facing camera's z points down, so the
  // upward specific force of gravity reads −g on z.
  const Eigen::Vector3d f = floor.specificForce_camera(1.0);
  EXPECT_NEAR(f.x(), 0.5, 1e-6);
  EXPECT_NEAR(f.y(), 0.0, 1e-9);
  EXPECT_NEAR(f.z(), -kGravity_mps2, 1e-6);
  EXPECT_NEAR(floor.specificForce_camera(floor.duration_s() / 2).x(), 0.0, 1e-6);  // cruise
  o.facing = Facing::Ceiling;
  EXPECT_NEAR(Walk(o, Eigen::Vector3d::Zero()).specificForce_camera(1.0).z(), kGravity_mps2, 1e-6);
}

}  // namespace
}  // namespace tunnelsim::sim
