#pragma once
// What of the scene a frame must draw, worked out on the CPU: the stretch of tunnel its view
// pyramid reaches, and whether a run of triangles can put a pixel in it. Culling changes no
// pixel; it saves llvmpipe the draws of surfaces metres outside a 5.5° view.

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "render/intrinsics.hpp"
#include "render/scene.hpp"

namespace tunnelsim::render {

/// The x the camera can see of a tunnel inside `bounds`: its view pyramid (to the far plane)
/// clipped to the box across the tunnel (y, z); empty (x0 > x1) when none of it is inside.
std::pair<double, double> xSpanInView(const Eigen::Isometry3d& T_world_camera, const Intrinsics& k, double far_m,
                                      const BoundingBox& bounds);

/// Whether any of triangles [first, last) (corners 3t, 3t+1, 3t+2) may have a pixel in the
/// view: none does when all three corners of each lie beyond one face of the view's pyramid
/// (a pixel of slack on each side).
bool anyInView(const std::vector<Eigen::Vector3d>& corners, size_t first, size_t last,
               const Eigen::Isometry3d& T_camera_world, const Intrinsics& k, double near_m, double far_m);

}  // namespace tunnelsim::render
