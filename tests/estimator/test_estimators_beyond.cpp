// The estimators beyond the paper: hold-last, IMU-aided prediction and the Kalman filter, each
// on synthetic readouts whose truth is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/estimators.hpp"

namespace tunnelsim::estimator {
namespace {

constexpr int64_t kPeriodUs = 100000;  // 10 Hz readout
constexpr double kDt = kPeriodUs * 1e-6;
constexpr int kRaw = 200;              // calibrates to 1.14 m
constexpr double kRange = (1.07 * kRaw - 100) / 100.0;

/// A readout of an interval whose mean speed is `mean_speed`, `share` of it in valid frames
/// (the sensor sums the flow of those only), with the accelerometer's increment `dv_x`.
Readout readout(int k, double mean_speed, double dv_x, int quality = 255, double share = 1.0) {
  Readout r;
  r.t_us = k * kPeriodUs;
  r.quality = quality;
  r.range_raw_cm = kRaw;
  r.frame_count_since_last_readout = quality > 0 ? 40 : 0;
  r.integration_timespan_us = quality > 0 ? static_cast<uint32_t>(share * kPeriodUs) : 0;
  r.pixel_flow_y_integral_rad = mean_speed * kDt * share / kRange;
  r.imu_samples = 50;
  r.imu_dv_x_mps = dv_x;
  return r;
}

Readout dark(int k, double dv_x) { return readout(k, 0.0, dv_x, 30, 0.1); }

/// Speed v(t) = v0 + a·t; readouts of interval means, dark in [gap_from, gap_to); the
/// accelerometer reads a + bias.
struct Ramp {
  double v0 = 0.5, a = 0.0, bias = 0.0;
  int n = 100, gap_from = 0, gap_to = 0;
  double truth() const { const double t = n * kDt; return v0 * t + 0.5 * a * t * t; }
  /// The readouts; without the accelerometer's columns (imu_samples 0) when `accelerometer` is false.
  SensorLog log(bool accelerometer = true) const {
    SensorLog out;
    for (int k = 1; k <= n; ++k) {
      const double mean = v0 + a * (k - 0.5) * kDt;
      const double dv = (a + bias) * kDt;
      out.push_back(k >= gap_from && k < gap_to ? dark(k, dv) : readout(k, mean, dv));
      if (!accelerometer) out.back().imu_samples = 0, out.back().imu_dv_x_mps = 0;
    }
    return out;
  }
};

double run(Estimator& e, const SensorLog& log) { return runEstimator(e, log).distance_m.back(); }

TEST(HoldLastEstimator, BridgesAGapWithTheLastGoodSpeed) {
  Ramp ramp;
  ramp.gap_from = 31, ramp.gap_to = 61;
  HoldLastEstimator hold;
  EXPECT_NEAR(run(hold, ramp.log()), ramp.truth(), 1e-9);  // a constant speed is bridged exactly
  ramp.a = 0.05;  // accelerating: the gap is bridged at the speed before it
  HoldLastEstimator held;
  const double before = ramp.v0 + ramp.a * 29.5 * kDt;
  double expected = 0;
  for (int k = 1; k <= ramp.n; ++k) expected += (k >= 31 && k < 61 ? before : ramp.v0 + ramp.a * (k - 0.5) * kDt) * kDt;
  EXPECT_NEAR(run(held, ramp.log()), expected, 1e-9);
}

TEST(ImuPredictionEstimator, IntegratesTheAccelerometerAcrossAGap) {
  Ramp ramp;
  ramp.a = 0.05, ramp.gap_from = 31, ramp.gap_to = 61;
  ImuPredictionEstimator imu;
  EXPECT_NEAR(run(imu, ramp.log()), ramp.truth(), 1e-9);
  HoldLastEstimator hold;  // what the accelerometer is worth here
  EXPECT_GT(std::abs(run(hold, ramp.log()) - ramp.truth()), 0.2);
}

TEST(ImuPredictionEstimator, LearnsTheAccelerometerBiasFromGoodFlow) {
  Ramp ramp;
  ramp.a = 0.02, ramp.bias = 0.3, ramp.n = 600, ramp.gap_from = 500, ramp.gap_to = 560;
  ImuPredictionOptions o;
  o.bias_time_s = 1.0;  // each good pair observes the bias exactly here: converge fast
  ImuPredictionEstimator imu(o);
  const double distance = run(imu, ramp.log());
  EXPECT_NEAR(imu.bias_mps2(), 0.3, 1e-6);
  EXPECT_NEAR(distance, ramp.truth(), 1e-6);
}

TEST(ImuPredictionEstimator, WithoutAccelerometerDataHoldsTheSpeed) {
  Ramp ramp;
  ramp.gap_from = 31, ramp.gap_to = 61;
  ImuPredictionEstimator imu;
  EXPECT_NEAR(run(imu, ramp.log(false)), ramp.truth(), 1e-9);
}

TEST(KalmanEstimator, FollowsGoodFlowAndBridgesAGapWithTheAccelerometer) {
  Ramp ramp;
  ramp.a = 0.05, ramp.bias = 0.1, ramp.n = 400, ramp.gap_from = 300, ramp.gap_to = 340;
  KalmanEstimator kalman;
  const double distance = run(kalman, ramp.log());
  EXPECT_NEAR(kalman.bias_mps2(), 0.1, 0.02);
  // The bias error left (≤ 0.02 m/s²) over the 4 s gap: ½·0.02·4² = 0.16 m at most.
  EXPECT_NEAR(distance, ramp.truth(), 0.16);
  HoldLastEstimator hold;
  EXPECT_GT(std::abs(run(hold, ramp.log()) - ramp.truth()), 0.35);
}

TEST(KalmanEstimator, CountsTheFramesTheSensorLeftOut) {
  // Every readout has half its frames valid: θ·r is half the interval's distance.
  SensorLog log;
  for (int k = 1; k <= 100; ++k) log.push_back(readout(k, 0.5, 0.0, 255, 0.5));
  KalmanEstimator kalman;
  StandardEstimator standard;
  // The first read has no interval to predict over and adds what the sensor says (0.025 m).
  EXPECT_NEAR(run(kalman, log), 5.0 - 0.025, 1e-6);
  EXPECT_NEAR(run(standard, log), 2.5, 1e-9);
}

TEST(KalmanEstimator, RejectsASpikeAndReanchorsOnAChangeThatLasts) {
  SensorLog log;
  for (int k = 1; k <= 100; ++k) log.push_back(readout(k, k == 50 ? 3.0 : 0.5, 0.0));  // one multipath spike
  KalmanEstimator kalman;
  EXPECT_NEAR(run(kalman, log), 5.0, 0.01);
  StandardEstimator standard;
  EXPECT_NEAR(run(standard, log), 5.25, 1e-9);

  // A real step of speed the accelerometer missed: after max_rejections the filter follows.
  SensorLog step;
  for (int k = 1; k <= 100; ++k) step.push_back(readout(k, k <= 50 ? 0.5 : 2.0, 0.0));
  KalmanOptions o;
  KalmanEstimator follows(o);
  const double distance = run(follows, step);
  EXPECT_NEAR(follows.speed_mps(), 2.0, 1e-3);
  EXPECT_NEAR(distance, 12.5, (o.max_rejections + 1) * 1.5 * kDt);
}

TEST(KalmanEstimator, WithoutAccelerometerPredictsAConstantSpeed) {
  Ramp ramp;
  ramp.gap_from = 31, ramp.gap_to = 61;
  KalmanEstimator kalman;
  EXPECT_NEAR(run(kalman, ramp.log(false)), ramp.truth(), 1e-6);
}

TEST(KalmanEstimator, ByDefaultTakesTheGyrosRotationOutOfTheFlow) {
  SensorLog log;
  for (int k = 1; k <= 100; ++k) {
    Readout r = readout(k, 0.5, 0.0);
    // A roll adds the same angle to flow and gyro, across the travel: the flow's norm grows.
    const double wobble = 0.02 * std::sin(k);
    r.pixel_flow_x_integral_rad += wobble;
    r.gyro_x_rate_integral_rad = wobble;
    log.push_back(r);
  }
  KalmanEstimator kalman;  // its measurement model is translation only
  EXPECT_NEAR(run(kalman, log), 5.0, 1e-6);
  KalmanOptions raw;
  raw.measurement.gyro_compensation = false;
  KalmanEstimator fooled(raw);
  EXPECT_GT(run(fooled, log) - 5.0, 0.1);  // the roll's angle read as travel
}

TEST(Estimators, EveryEstimatorRunsByName) {
  const std::map<std::string, DistanceTrack> tracks = runEstimators({}, Ramp().log());
  for (const char* name : {"standard", "prediction", "prediction_integration_timespan", "hold_last", "imu_prediction",
                           "kalman"}) {
    ASSERT_TRUE(tracks.count(name)) << name;
    EXPECT_NEAR(tracks.at(name).distance_m.back(), 5.0, 1e-6) << name;
  }
}


/// Two sensors' logs of the same flight: the module's own goes dark over [gap_from, gap_to),
/// the extra sensor sees all of it; the carrier doubles its speed inside the gap; no accelerometer.
struct TwoSensors {
  SensorLog own, extra;
  double truth = 0;
  TwoSensors(int gap_from = 20, int gap_to = 70) {
    for (int k = 1; k <= 100; ++k) {
      const double v = k <= 30 ? 0.5 : 1.0;
      truth += v * kDt;
      own.push_back(k >= gap_from && k < gap_to ? dark(k, 0.0) : readout(k, v, 0.0));
      extra.push_back(readout(k, v, 0.0, 200));
      own.back().imu_samples = extra.back().imu_samples = 0;
    }
  }
};

TEST(SeveralSensors, TheKalmanFilterMeasuresEachAndTheOtherCoversTheOwnsGap) {
  const TwoSensors f;
  KalmanEstimator alone, fused;
  const double own_only = runEstimator(alone, f.own).distance_m.back();
  const double both = runEstimator(fused, f.own, {f.extra}).distance_m.back();
  EXPECT_LT(own_only, f.truth - 1.5);            // it held 0.5 m/s through the gap
  EXPECT_NEAR(both, f.truth, 0.01 * f.truth);    // the extra sensor measured the change
}

TEST(SeveralSensors, TheOthersReadTheBestQualitysRowWithItsOwnRange) {
  TwoSensors f;
  f.extra[40].range_raw_cm = 0;  // the extra's lidar lost one echo: its own last range stands in
  f.own[40].range_raw_cm = 900;  // the own lidar's is not the extra's
  const SensorLog merged = mergeByQuality(f.own, {f.extra});
  ASSERT_EQ(merged.size(), f.own.size());
  EXPECT_EQ(merged[5].quality, 255);          // the module's own, better than the extra's 200
  EXPECT_EQ(merged[40].quality, 200);         // in the own's gap: the extra's row
  EXPECT_EQ(merged[40].range_raw_cm, kRaw);   // with the extra's own last range
  StandardEstimator standard;
  EXPECT_NEAR(runEstimator(standard, f.own, {f.extra}).distance_m.back(), f.truth, 0.01 * f.truth);
}

TEST(SeveralSensors, LogsThatDoNotShareTheirReadsAreAnError) {
  TwoSensors f;
  f.extra[10].t_us += 1;
  StandardEstimator standard;
  EXPECT_THROW(runEstimator(standard, f.own, {f.extra}), LogError);
  f.extra.pop_back();
  EXPECT_THROW(mergeByQuality(f.own, {f.extra}), LogError);
}

TEST(SeveralSensors, OneSensorsSpikeIsGatedWhileTheOtherIsMeasured) {
  TwoSensors f(0, 0);  // the module's own sees the whole flight
  for (int k : {50, 51, 52}) f.extra[k].pixel_flow_y_integral_rad *= 10;  // a multipath range, say
  KalmanEstimator fused;
  EXPECT_NEAR(runEstimator(fused, f.own, {f.extra}).distance_m.back(), f.truth, 0.01 * f.truth);
}

}  // namespace
}  // namespace tunnelsim::estimator
