#include <gtest/gtest.h>

#include <cmath>

#include "estimator/estimators.hpp"
#include "estimator/score.hpp"

namespace tunnelsim::estimator {
namespace {

constexpr int64_t kPeriodUs = 100000;  // 10 Hz readout

/// Raw lidar value whose calibrated range is exactly `range_m` (for 1.07·raw − 100 with
/// range 1.14 m: raw = 200).
constexpr int kRawFor114cm = 200;
constexpr double kRange = (1.07 * kRawFor114cm - 100) / 100.0;

/// A readout of a module moving at `speed` past a surface kRange away.
Readout moving(int64_t t_us, double speed_mps, int quality = 255) {
  Readout r;
  r.t_us = t_us;
  r.quality = quality;
  r.range_raw_cm = kRawFor114cm;
  r.frame_count_since_last_readout = quality > 0 ? 40 : 0;
  r.integration_timespan_us = quality > 0 ? kPeriodUs : 0;
  r.pixel_flow_y_integral_rad = speed_mps * kPeriodUs * 1e-6 / kRange;
  return r;
}

/// Low-quality readout: the sensor saw almost nothing.
Readout dark(int64_t t_us) {
  Readout r = moving(t_us, 0.0, 40);
  r.integration_timespan_us = 10000;
  return r;
}

/// A prediction estimator that has had its first read at t = 0: under the default velocity
/// reading a read's speed needs the interval since the previous read, which the first lacks.
PredictionEstimator startedAtZero(PredictionOptions o = {}) {
  PredictionEstimator p(o);
  p.update(moving(0, 0.0));
  return p;
}

TEST(Measurement, CalibratesRangeAndKeepsLastOnNoReturn) {
  Measurement m;
  Readout r;
  r.range_raw_cm = 200;
  EXPECT_DOUBLE_EQ(m.updateRange(r), 1.14);
  r.range_raw_cm = 0;
  EXPECT_DOUBLE_EQ(m.updateRange(r), 1.14);
}

TEST(Measurement, AngleIsNormOrOneAxis) {
  Readout r;
  r.pixel_flow_x_integral_rad = 0.03;
  r.pixel_flow_y_integral_rad = -0.04;
  EXPECT_DOUBLE_EQ(Measurement({FlowAxis::Norm}).angleRad(r), 0.05);
  EXPECT_DOUBLE_EQ(Measurement({FlowAxis::X}).angleRad(r), 0.03);
  EXPECT_DOUBLE_EQ(Measurement({FlowAxis::Y}).angleRad(r), 0.04);
}

TEST(Measurement, GyroCompensationRemovesPureRotation) {
  Readout r;
  r.pixel_flow_x_integral_rad = 0.02;
  r.gyro_x_rate_integral_rad = 0.02;
  MeasurementOptions o;
  o.gyro_compensation = true;
  EXPECT_DOUBLE_EQ(Measurement(o).angleRad(r), 0.0);
  EXPECT_DOUBLE_EQ(Measurement().angleRad(r), 0.02);
}

TEST(StandardEstimator, ConstantVelocityGivesExactDistance) {
  StandardEstimator standard;
  PredictionEstimator prediction;
  double s = 0, p = 0;
  for (int k = 1; k <= 100; ++k) {
    s = standard.update(moving(k * kPeriodUs, 0.5));
    p = prediction.update(moving(k * kPeriodUs, 0.5));
  }
  EXPECT_NEAR(s, 5.0, 1e-9);
  EXPECT_NEAR(p, 5.0, 1e-9);
}

/// Speed rising linearly, v(t) = 0.2 + 0.1·t, readouts of its mean over each interval; readouts
/// in [gap_from, gap_to) are dark.
SensorLog linearRamp(int n, int gap_from, int gap_to) {
  SensorLog log;
  for (int k = 1; k <= n; ++k) {
    const double t_mid = (k - 0.5) * kPeriodUs * 1e-6;
    const double v_mean = 0.2 + 0.1 * t_mid;  // mean of a linear speed = speed at the midpoint
    log.push_back(k >= gap_from && k < gap_to ? dark(k * kPeriodUs) : moving(k * kPeriodUs, v_mean));
  }
  return log;
}

double rampDistance(double t) { return 0.2 * t + 0.05 * t * t; }

TEST(StandardEstimator, UnderCountsALowQualityGapByTheGap) {
  const SensorLog log = linearRamp(60, 21, 41);
  StandardEstimator standard;
  const double s = runEstimator(standard, log).distance_m.back();
  const double gap = rampDistance(4.0) - rampDistance(2.0);
  EXPECT_NEAR(s, rampDistance(6.0) - gap, 1e-9);
}

TEST(PredictionEstimator, RecoversAGapInALinearVelocityProfile) {
  const SensorLog log = linearRamp(60, 21, 41);
  for (PredictionCombine combine : {PredictionCombine::Median, PredictionCombine::LeastSquares}) {
    PredictionOptions o;
    o.combine = combine;
    PredictionEstimator prediction(o);
    EXPECT_NEAR(runEstimator(prediction, log).distance_m.back(), rampDistance(6.0), 1e-9)
        << "combine " << int(combine);
  }
}

TEST(PredictionEstimator, MeanOfThePapersPredictionsLagsByTheNewestSample) {
  // The paper sets a[j] = 0, so the newest sample predicts its own speed unchanged; the mean
  // of 10 predictions then lags a ramp by (v(t_p) − v[j]) / 10. Over this 20-readout gap that is
  // 0.01 · Σ 0.1·(t_p − 1.95) = 0.021 m short, against a 0.7 m gap the standard loses whole.
  const SensorLog log = linearRamp(60, 21, 41);
  PredictionEstimator mean;
  StandardEstimator standard;
  const double gap = rampDistance(4.0) - rampDistance(2.0);
  EXPECT_NEAR(runEstimator(mean, log).distance_m.back(), rampDistance(6.0) - 0.021, 1e-9);
  EXPECT_NEAR(runEstimator(standard, log).distance_m.back(), rampDistance(6.0) - gap, 1e-9);
}

TEST(PredictionEstimator, PredictsFromThePapersFormula) {
  // Two samples: v=1 at t=0.05, v=2 at t=0.15. a[0] = 10, a[1] = 0.
  // t_p = 0.25: v_pred = {1 + 0.2·10, 2 + 0} = {3, 2}; mean 2.5.
  PredictionEstimator p = startedAtZero();
  p.update(moving(kPeriodUs, 1.0));
  p.update(moving(2 * kPeriodUs, 2.0));
  EXPECT_NEAR(p.predict(2 * 250000), 2.5, 1e-9);
}

TEST(PredictionEstimator, HistoryLengthLimitsTheSamplesUsed) {
  // With history 1 the prediction is the last good velocity, whatever came before.
  PredictionOptions o;
  o.history = 1;
  PredictionEstimator p(o);
  p.update(moving(kPeriodUs, 5.0));
  p.update(moving(2 * kPeriodUs, 1.0));
  EXPECT_NEAR(p.predict(2 * 10000000), 1.0, 1e-9);
}

TEST(PredictionEstimator, ClampsANegativePredictionToZero) {
  PredictionEstimator clamped = startedAtZero();
  PredictionOptions o;
  o.clamp_negative = false;
  PredictionEstimator free = startedAtZero(o);
  for (PredictionEstimator* p : {&clamped, &free}) {
    p->update(moving(kPeriodUs, 1.0));
    p->update(moving(2 * kPeriodUs, 0.5));
  }
  EXPECT_EQ(clamped.predict(2 * 5000000), 0.0);
  EXPECT_LT(free.predict(2 * 5000000), 0.0);
}

/// Walking at 0.5 m/s, then one readout whose only valid frame (2.5 ms) matched noise: 3 px of
/// flow, quality 150, then 10 dark readouts.
SensorLog noiseMatchThenDark() {
  SensorLog log;
  for (int k = 0; k <= 20; ++k) log.push_back(moving(k * kPeriodUs, 0.5));
  Readout noise = moving(21 * kPeriodUs, 0.0, 150);
  noise.frame_count_since_last_readout = 1;
  noise.integration_timespan_us = 2500;
  noise.pixel_flow_y_integral_rad = 3.0 * 24e-6 / 16e-3;  // 3 px at f = 16 mm, 24 µm pixels
  log.push_back(noise);
  for (int k = 22; k <= 31; ++k) log.push_back(dark(k * kPeriodUs));
  return log;
}

TEST(PredictionEstimator, ANoiseMatchedReadoutDoesNotCarryAPredictionPastTheCarriersSpeed) {
  const SensorLog log = noiseMatchThenDark();
  const double walked = 0.5 * 2.1 + 0.0045 * kRange;  // 21 good readouts, then the noise step
  PredictionEstimator read_interval;                    // the default
  const DistanceTrack a = runEstimator(read_interval, log);
  // The bridged second: at most the carrier's 0.5 m/s. (The noise sample reads 0.05 m/s, so the
  // paper's extrapolation heads down and the clamp holds it at zero: short, not dangerous.)
  EXPECT_LE(a.distance_m.back() - walked, 0.5 * 1.0 + 1e-9);
  EXPECT_GE(a.distance_m.back() - walked, -1e-9);

  PredictionOptions o;
  o.velocity = PredictionVelocity::IntegrationTimespan;
  PredictionEstimator timespan(o);
  const DistanceTrack b = runEstimator(timespan, log);
  // The noise frame's 0.0045 rad × 1.14 m in 2.5 ms is 2 m/s; its extrapolation overshoots.
  EXPECT_GT(b.distance_m.back() - walked, 1.0);
}

TEST(PredictionEstimator, BothVelocityReadingsAgreeWhenEveryFrameIsValid) {
  const SensorLog log = linearRamp(60, 21, 41);
  PredictionOptions o;
  o.velocity = PredictionVelocity::IntegrationTimespan;
  PredictionEstimator timespan(o), read_interval;
  EXPECT_NEAR(runEstimator(timespan, log).distance_m.back(), runEstimator(read_interval, log).distance_m.back(),
              1e-9);
}

TEST(PredictionEstimator, WithoutHistoryTakesTheMeasurement) {
  PredictionEstimator p;
  Readout r = moving(kPeriodUs, 0.5, 50);
  EXPECT_NEAR(p.update(r), 0.05, 1e-12);
}

TEST(PredictionEstimator, QualityAtTheThresholdIsPredicted) {
  // "while quality > 100": a readout of exactly 100 is bridged, not measured.
  PredictionEstimator p = startedAtZero();
  p.update(moving(kPeriodUs, 1.0));
  const double d = p.update(moving(2 * kPeriodUs, 3.0, 100));
  EXPECT_NEAR(d, 0.1 + 0.1, 1e-9);
}

TEST(Score, FinalErrorAndRmseAgainstReference) {
  DistanceTrack est;
  est.t_us = {100000, 200000};
  est.distance_m = {1.0, 2.5};
  ReferenceTrack ref{{0, 200000}, {0.0, 2.0}};
  const Score s = score(est, ref);
  EXPECT_DOUBLE_EQ(s.distance_m, 2.5);
  EXPECT_DOUBLE_EQ(s.error_m, 0.5);
  EXPECT_DOUBLE_EQ(s.error_pct, 25.0);
  EXPECT_NEAR(s.rmse_m, std::sqrt((0.0 + 0.25) / 2), 1e-12);  // reference at 0.1 s is 1.0
}

}  // namespace
}  // namespace tunnelsim::estimator
