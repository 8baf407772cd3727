#pragma once
// A Kalman filter along the track, the accelerometer as its input and the flow as its
// measurement. The state over one read interval is x = [d, v, b]: d the distance since the
// previous read, v the speed (m/s) and b the accelerometer's bias along the track (m/s²).
// d restarts at 0 with no covariance at each read, so θ·r (the interval's displacement) is
// measured directly and the distance s = Σ d̂ needs no state of its own.
//
// Predict, Δt the read interval and a = Δv_x/Δt the mean specific force along the track:
//   d = v·Δt + ½(a − b)·Δt²,   v ← v + (a − b)·Δt,   b ← b
//   F = [[0, Δt, −½Δt²], [0, 1, −Δt], [0, 0, 1]]   (the d row: d starts each interval at 0)
//   Q = q·[[Δt³/3, Δt²/2, 0], [Δt²/2, Δt, 0], [0, 0, 0]] + diag(0, 0, q_b·Δt)
// with q = accel_noise² (the accelerometer's noise, vibration and the tilt's gravity leak it
// does not know). A readout without accelerometer data (imu_samples = 0) predicts a constant
// speed (a = b = 0 in F, b untouched) with q = motion_noise², how fast the carrier's speed wanders.
//
// Before the first accepted measurement there is nothing to predict from: the filter adds what
// the sensor says (θ·r), as the paper's prediction does, and starts on the first good readout.
// A speed or an interval's distance below zero becomes zero (clamp_negative): the flow's θ is
// unsigned, so every estimator here measures forward travel, and the distance never falls.
//
// Update, when the quality is above the threshold and a frame was valid. The PX4Flow sums the
// flow of its valid frames only, so θ·r measures the distance covered during the valid share
// of the interval, share = integration_timespan/Δt:
//   z = θ·r,   H = [share, 0, 0],   R = (Δt·σ_flow·255/quality)²·share + (z·σ_r/r)²
// (the flow noise of n valid frames adds up as √n; in terms of d it is σ²/share, growing as the
// quality and the valid share fall; the lidar's relative noise scales the whole reading).
// Innovation gating: ν = z − share·d̂ with ν² > gate²·S (S = share²·P_dd + R) is rejected as a
// spike (a stuck or multipath range, a frame of noise); after max_rejections in a row the
// filter re-anchors on the measurement instead, so a real change of speed is not locked out.

#include "estimator/measurement.hpp"

namespace tunnelsim::estimator {

/// The filter's measurement model is the translation's flow, so it reads the flow with the
/// gyro's integral over the same valid frames taken out (a rotation of the module is not travel).
constexpr MeasurementOptions derotatedFlow() {
  MeasurementOptions m;
  m.gyro_compensation = true;
  return m;
}

struct KalmanOptions {
  MeasurementOptions measurement = derotatedFlow();  ///< how θ and r are read: gyro-compensated
  int quality_threshold = 100;          ///< readouts with quality above it are measured
  Real flow_noise_mps = 0.05;         ///< σ of the flow's speed at quality 255, all frames valid
  Real range_noise_m = 0.025;         ///< Lidar Lite v3: ±2.5 cm beyond 1 m (datasheet)
  Real accel_noise_mps2_rt_hz = 0.1;  ///< with the accelerometer: what it does not explain
  Real motion_noise_mps2_rt_hz = 1.0; ///< without it: the carrier's own changes of speed
  Real bias_walk_mps2_rt_s = 0.01;    ///< how fast the accelerometer's bias may wander
  Real initial_speed_sigma_mps = 1.0; ///< σ of the speed before the first measurement
  Real initial_bias_sigma_mps2 = 0.3; ///< σ of the bias before the first measurement
  Real gate_sigma = 3.0;              ///< innovations beyond gate·√S are rejected
  int max_rejections = 10;              ///< then the filter re-anchors on the measurement
  bool clamp_negative = true;           ///< a speed or distance step below zero becomes zero
};

class KalmanEstimator final : public Estimator {
 public:
  explicit KalmanEstimator(KalmanOptions options = {});
  Real update(const Readout& r) override { return updateSensors(&r, 1); }
  /// One measurement per sensor of the read, each gated on its own, in turn on the same
  /// interval's displacement.
  bool fusesSensors() const override { return true; }
  Real updateSensors(const Readout* rows, int n) override;
  Real speed_mps() const { return x_[1]; }
  Real bias_mps2() const { return x_[2]; }

 private:
  void predict(Real dt_s, Real accel, bool has_accel);
  /// Returns false when the innovation fails the gate.
  bool correct(Real z_m, Real share, Real r_m2);
  /// Starts (or restarts) the state on a measured displacement z of the valid share of dt.
  void anchor(Real z_m, Real share, Real r_m2, Real dt_s, Real end_speed_offset);

  KalmanOptions options_;
  Measurement measure_[kMaxFlowSensors];  ///< each sensor's θ and its own rangefinder's range
  ReadInterval interval_;
  Real x_[3] = {0, 0, 0};
  Real P_[3][3] = {};
  Real distance_m_ = 0.0;
  int rejections_ = 0;
  bool anchored_ = false;
};

}  // namespace tunnelsim::estimator
