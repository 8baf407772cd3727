#include "estimator/measurement.hpp"

#include <cmath>

namespace tunnelsim::estimator {

Real Measurement::angleRad(const Readout& r) const {
  Real x = r.pixel_flow_x_integral_rad;
  Real y = r.pixel_flow_y_integral_rad;
  if (options_.gyro_compensation) {
    // A pure rotation makes each flow integral equal the gyro integral about the same axis.
    x -= r.gyro_x_rate_integral_rad;
    y -= r.gyro_y_rate_integral_rad;
  }
  switch (options_.axis) {
    case FlowAxis::X: return std::abs(x);
    case FlowAxis::Y: return std::abs(y);
    case FlowAxis::Norm: break;
  }
  return std::sqrt(x * x + y * y);  // correctly rounded everywhere, unlike hypot: host and flight agree
}

Real Measurement::updateRange(const Readout& r) {
  if (r.range_m > 0) return range_m_ = r.range_m;  // an autopilot's, calibrated already
  // 0 is the Lidar Lite's "no return"; a raw value the calibration maps to no range at all
  // (below 93 cm raw) can only be a fault. Either way the last good range stands.
  const Real range_m = (options_.range_scale * r.range_raw_cm + options_.range_offset_cm) / Real(100);
  if (r.range_raw_cm > 0 && range_m > 0) range_m_ = range_m;
  return range_m_;
}

}  // namespace tunnelsim::estimator
