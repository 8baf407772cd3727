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

Real readoutRange_m(const Readout& r, const MeasurementOptions& options) {
  if (r.range_m > 0) return r.range_m;  // an autopilot's, calibrated already
  // A raw value the calibration maps to no range at all (below 93 cm raw) can only be a fault.
  const Real range_m = (options.range_scale * r.range_raw_cm + options.range_offset_cm) / Real(100);
  return r.range_raw_cm > 0 && range_m > 0 ? range_m : Real(0);
}

Real Measurement::updateRange(const Readout& r) {
  // 0 is the Lidar Lite's "no return", or a fault: either way the last good range stands.
  if (const Real range_m = readoutRange_m(r, options_); range_m > 0) range_m_ = range_m;
  return range_m_;
}

}  // namespace tunnelsim::estimator
