#include "estimator/imu_prediction.hpp"

#include <algorithm>

namespace tunnelsim::estimator {

void ImuPredictionEstimator::learnBias(Real mean_speed, Real accel, Real dt_s) {
  if (previous_good_) {
    const Real span_s = Real(0.5) * (previous_dt_s_ + dt_s);
    const Real observed =
        (Real(0.5) * previous_accel_ * previous_dt_s_ + Real(0.5) * accel * dt_s - (mean_speed - previous_mean_speed_)) / span_s;
    bias_mps2_ += std::min(Real(1), span_s / options_.bias_time_s) * (observed - bias_mps2_);
  }
  previous_good_ = true;
  previous_mean_speed_ = mean_speed;
  previous_accel_ = accel;
  previous_dt_s_ = dt_s;
}

Real ImuPredictionEstimator::update(const Readout& r) {
  const Real range_m = measure_.updateRange(r);
  const Real step_m = measure_.angleRad(r) * range_m;
  const Real dt_s = interval_.next_us(r) * Real(1e-6);
  const bool has_accel = r.imu_samples > 0 && dt_s > 0;
  const Real accel = meanForwardAccel_mps2(r, dt_s);
  if (goodFlow(r, options_.quality_threshold)) {
    distance_m_ += step_m;
    if (dt_s > 0) {
      const Real mean_speed = step_m / dt_s;
      speed_mps_ = mean_speed + (has_accel ? Real(0.5) * (accel - bias_mps2_) * dt_s : Real(0));
      has_speed_ = true;
      if (has_accel) learnBias(mean_speed, accel, dt_s);
      else previous_good_ = false;
    }
    return distance_m_;
  }
  previous_good_ = false;
  if (!has_speed_) {
    distance_m_ += step_m;  // nothing to bridge from yet: take what the sensor says
    return distance_m_;
  }
  Real next_speed = speed_mps_ + (has_accel ? (accel - bias_mps2_) * dt_s : Real(0));
  if (options_.clamp_negative) next_speed = std::max(next_speed, Real(0));
  distance_m_ += Real(0.5) * (speed_mps_ + next_speed) * dt_s;
  speed_mps_ = next_speed;
  return distance_m_;
}

}  // namespace tunnelsim::estimator
