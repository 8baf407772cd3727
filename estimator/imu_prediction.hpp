#pragma once
// IMU-aided prediction, the paper's future work: "use the accelerometer to predict missing
// flow values when the optical flow quality is bad". Good flow anchors the speed and teaches
// the accelerometer's bias; across bad readouts the accelerometer carries the speed.
//
// Per readout, Δt the read interval, a = Δv_x/Δt the mean specific force along the track
// (camera x) from the logged increment, b the bias estimate, v the speed at the read:
//
//   good:  s ← s + θ·r,   v̄ = θ·r/Δt,   v ← v̄ + ½(a − b)·Δt           (the interval's end)
//          with the previous readout good too, the change of mean speed between the two
//          intervals' midpoints is what the accelerometer should have integrated:
//            b_obs = [½a'Δt' + ½aΔt − (v̄ − v̄')] / [½(Δt' + Δt)]
//            b ← b + min(1, ½(Δt'+Δt)/τ)·(b_obs − b)                      (τ: bias_time_s)
//   bad:   v_new = v + (a − b)·Δt (≥ 0 with clamp_negative),
//          s ← s + ½(v + v_new)·Δt,   v ← v_new
//
// A constant tilt of the module leaks g·sin(tilt) into a; the bias estimate takes it in with
// the sensor's own offset. A readout without accelerometer data (imu_samples = 0) holds v.

#include "estimator/measurement.hpp"

namespace tunnelsim::estimator {

struct ImuPredictionOptions {
  MeasurementOptions measurement;  ///< how θ and r are read
  int quality_threshold = 100;     ///< readouts with quality above it are measured
  /// Time constant of the bias estimate (s). Each good pair's b_obs carries the flow's speed
  /// noise divided by the interval (≈ 0.3 m/s² at 10 Hz); 10 s averages a hundred of them.
  Real bias_time_s = 10.0;
  bool clamp_negative = true;      ///< a bridged speed below zero becomes zero
};

class ImuPredictionEstimator final : public Estimator {
 public:
  explicit ImuPredictionEstimator(ImuPredictionOptions options = {})
      : options_(options), measure_(options.measurement) {}
  Real update(const Readout& r) override;
  Real bias_mps2() const { return bias_mps2_; }

 private:
  void learnBias(Real mean_speed, Real accel, Real dt_s);

  ImuPredictionOptions options_;
  Measurement measure_;
  ReadInterval interval_;
  Real distance_m_ = 0.0;
  Real speed_mps_ = 0.0;   ///< at the last read
  Real bias_mps2_ = 0.0;
  bool has_speed_ = false;
  bool previous_good_ = false;
  Real previous_mean_speed_ = 0.0, previous_accel_ = 0.0, previous_dt_s_ = 0.0;
};

}  // namespace tunnelsim::estimator
