#pragma once
// The paper's two distance estimators: standard and prediction.

#include <array>

#include "estimator/measurement.hpp"

namespace tunnelsim::estimator {

/// s = Σ θ·r over every readout, whatever its quality.
class StandardEstimator final : public Estimator {
 public:
  explicit StandardEstimator(MeasurementOptions m = {}) : measure_(m) {}
  Real update(const Readout& r) override;

 private:
  Measurement measure_;
  Real distance_m_ = 0.0;
};

/// How the per-sample predictions v_predicted[i] become one velocity.
enum class PredictionCombine {
  Mean,          ///< mean of v_predicted (the natural reading of the paper)
  Median,        ///< median of v_predicted (robust to one bad sample)
  LeastSquares,  ///< least-squares line through (t[i], v[i]), evaluated at t_p
};

/// What "the velocity received" is. Over a read interval Δt the good branch adds θ·r, the
/// displacement of the whole interval (frames the sensor left out count as no motion), and the
/// bad branch adds v·Δt; only v = θ·r/Δt makes the two measure the same thing. Dividing by the
/// integration timespan instead gives the speed over the valid frames alone: a readout whose one
/// valid frame matched noise (a timespan of one frame) then yields a speed 40 times too large
/// for every bad readout it bridges.
enum class PredictionVelocity {
  ReadInterval,         ///< v = θ·r / Δt, Δt the time since the previous read (default)
  IntegrationTimespan,  ///< v = θ·r / integration_timespan (the sensor's valid-frame time)
};

/// The history is a fixed ring (flight code allocates nothing): 6.4 s at 10 Hz.
inline constexpr int kMaxPredictionHistory = 64;

struct PredictionOptions {
  MeasurementOptions measurement;      ///< how θ and r are read
  int quality_threshold = 100;         ///< readouts with quality above it are measured
  /// Good velocities remembered (j+1 in the paper), at most kMaxPredictionHistory. 10 at the
  /// module's 10 Hz readout is 1 s: two strides of a walking carrier (1.8 Hz), so a prediction
  /// does not extrapolate the surge of half a step.
  int history = 10;
  PredictionCombine combine = PredictionCombine::Mean;  ///< how predictions are combined
  bool clamp_negative = true;          ///< a predicted speed below zero becomes zero
  PredictionVelocity velocity = PredictionVelocity::ReadInterval;  ///< how v is read
};

/// The paper's prediction algorithm: while quality is above the threshold, distance grows by
/// θ·r and v = θ·r/Δt is remembered (Δt per PredictionVelocity); below it, the velocity is
/// extrapolated from the history (a[i] = (v[j]−v[i])/(t[j]−t[i]),
/// v_pred[i] = v[i] + (t_p−t[i])·a[i]) and the readout's interval is bridged with it. Samples
/// are stamped at their interval's midpoint and t_p is the midpoint of the bridged interval, so
/// a linearly changing speed is bridged exactly.
class PredictionEstimator final : public Estimator {
 public:
  explicit PredictionEstimator(PredictionOptions options = {});
  Real update(const Readout& r) override;
  /// Velocity predicted for the time t2_p_us / 2 (µs) from the current history; 0 without history.
  Real predict(int64_t t2_p_us) const;

 private:
  /// A remembered speed and twice its interval's midpoint in µs: integer times keep their
  /// differences exact in float builds too, however long the flight.
  struct Sample {
    int64_t t2_us;
    Real v_mps;
  };
  /// The i-th remembered sample, oldest first.
  const Sample& sample(int i) const { return ring_[(first_ + i) % kMaxPredictionHistory]; }
  void remember(Sample s);

  PredictionOptions options_;
  Measurement measure_;
  std::array<Sample, kMaxPredictionHistory> ring_{};
  int first_ = 0, count_ = 0;
  ReadInterval interval_;
  Real distance_m_ = 0.0;
};

}  // namespace tunnelsim::estimator
