#pragma once
// What a view sees, worked out on the CPU for the surface cache: a coarse grid of rays through
// the image, each meeting the nearest of the triangles in view. It stands in for a 16² render
// and its read-back, which under llvmpipe cost as much as a whole draw (a pipeline flush).

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "render/intrinsics.hpp"
#include "render/scene.hpp"

namespace tunnelsim::render {

/// The triangles a probe looks at: corners 3t, 3t+1, 3t+2 of triangle t, with their surface
/// coordinates, in runs of one material each (the runs this frame's culling kept).
struct ProbeTriangles {
  const std::vector<Eigen::Vector3d>& corners;
  const std::vector<Eigen::Vector2d>& surface_m;
  const std::vector<MaterialSpan>& spans;
  const std::vector<std::pair<size_t, size_t>>& in_view;  ///< per span, its triangles [first, last)
};

/// Where the probe's rays met the scene, from the camera along the world's axes.
struct ProbedPoints {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double radius_m = 0;  ///< the farthest of them from the centroid
  int hits = 0;
};

/// The direction (x, y, 1), camera frame, of the ray through the centre of probe cell (x, y).
inline Eigen::Vector2d probeRay(int x, int y, int side, const Intrinsics& k) {
  return {((x + 0.5) * k.width / side - k.cx) / k.fx, ((y + 0.5) * k.height / side - k.cy) / k.fy};
}

/// The most cells a probe has (32 a side).
constexpr int kMaxProbeCells = 1024;

/// Fills `probe` (side × side texels of 4 floats, row 0 the image's top) with what the ray
/// through the centre of each cell of a side × side grid over the image meets first between
/// `near_m` and `far_m`: its surface coordinates (u from the camera's x, v), its depth (z in
/// the camera frame) and its material + 1; zeros where it meets nothing. Throws
/// std::invalid_argument unless 1 ≤ side and side² ≤ kMaxProbeCells.
ProbedPoints probeView(const ProbeTriangles& triangles, const Eigen::Isometry3d& T_world_camera, const Intrinsics& k,
                       double near_m, double far_m, int side, float* probe);

}  // namespace tunnelsim::render
