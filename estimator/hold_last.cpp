#include "estimator/hold_last.hpp"

namespace tunnelsim::estimator {

Real HoldLastEstimator::update(const Readout& r) {
  const Real range_m = measure_.updateRange(r);
  const Real step_m = measure_.angleRad(r) * range_m;
  const Real dt_s = interval_.next_us(r) * Real(1e-6);
  if (goodFlow(r, options_.quality_threshold)) {
    distance_m_ += step_m;
    if (dt_s > 0) speed_mps_ = step_m / dt_s, has_speed_ = true;
  } else {
    distance_m_ += has_speed_ ? speed_mps_ * dt_s : step_m;
  }
  return distance_m_;
}

}  // namespace tunnelsim::estimator
