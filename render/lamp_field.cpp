#include "render/lamp_field.hpp"

#include <cmath>

namespace tunnelsim::render {

void LampField::add(const Eigen::Vector3d& lamp, const Eigen::Vector3d& p0) {
  const Eigen::Vector3d d = lamp - p0;
  const double r2 = d.squaredNorm(), r = std::sqrt(r2), inv3 = 1.0 / (r2 * r);
  // ∂/∂p of d/r³ with d = L − p: 3·d·dᵀ/r⁵ − I/r³.
  const Eigen::Matrix3d j = 3.0 * inv3 / r2 * d * d.transpose() - inv3 * Eigen::Matrix3d::Identity();
  w += d * inv3 - j * p0;
  jacobian += j;
  ++lamps;
}

bool joinsField(double distance_m, double radius_m, double tolerance) {
  if (!(tolerance > 0) || distance_m <= radius_m) return false;
  const double ratio = radius_m / (distance_m - radius_m);
  return 3.0 * ratio * ratio <= tolerance;
}

}  // namespace tunnelsim::render
