#pragma once
// The diffuse light of the tunnel lamps far from a view, as one linear field over it. A lamp
// metres away lights a view centimetres wide with an irradiance vector E·l that barely turns
// or fades across it: summed over such lamps it is W(p) ≈ W(p₀) + J·(p − p₀), nine
// multiply-adds a pixel in place of a square root and a dozen operations per lamp.

#include <Eigen/Core>

namespace tunnelsim::render {

/// Σ (L − p) / |L − p|³ over lamps L, and its Jacobian in p, both linear in the lamps.
struct LampField {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< at p = 0 (extrapolated from p₀)
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
  int lamps = 0;
  /// Adds the lamp at `lamp`, expanded about `p0` (both from the camera).
  void add(const Eigen::Vector3d& lamp, const Eigen::Vector3d& p0);
  /// W at p, to first order.
  Eigen::Vector3d at(const Eigen::Vector3d& p) const { return w + jacobian * p; }
};

/// Whether a lamp at `distance_m` from the centre of a view `radius_m` in radius may join the
/// field: the first-order expansion of d/|d|³ errs by 3·(δ/r)² of its size at δ from p₀, to
/// leading order, and `tolerance` bounds that (taking r as its least over the view).
bool joinsField(double distance_m, double radius_m, double tolerance);

}  // namespace tunnelsim::render
