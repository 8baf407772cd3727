#include "render/lighting.hpp"

#include <cmath>

namespace tunnelsim::render {

double Projector::zeroOrderPeakIntensity() const {
  return zero_order_w / (2 * M_PI * sigma_rad * sigma_rad);
}

double Projector::peakIntensity() const {
  const double span = 2 * std::tan(half_fov_rad);      // pattern width in tangent-plane units
  const double elements = span / pitch_rad;            // dots (or lines) across
  if (pattern == PatternKind::Lines) {
    // Each line carries power/elements along its length `span`, Gaussian across.
    return power_w / elements / (span * std::sqrt(2 * M_PI) * sigma_rad);
  }
  return power_w / (elements * elements) / (2 * M_PI * sigma_rad * sigma_rad);
}

}  // namespace tunnelsim::render
