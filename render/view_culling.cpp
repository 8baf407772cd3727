#include "render/view_culling.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace tunnelsim::render {

namespace {

/// A convex polygon of at most 12 corners, on the stack: clipping runs every frame.
struct Polygon {
  std::array<Eigen::Vector3d, 12> p;
  int n = 0;
  void add(const Eigen::Vector3d& v) { p[n++] = v; }
};

/// The part of `face` where sign·(p[axis] − limit) ≤ 0 (Sutherland–Hodgman; one plane adds
/// at most one corner).
Polygon clip(const Polygon& face, int axis, double sign, double limit) {
  Polygon kept;
  for (int i = 0; i < face.n; ++i) {
    const Eigen::Vector3d &a = face.p[i], &b = face.p[(i + 1) % face.n];
    const double da = sign * (a[axis] - limit), db = sign * (b[axis] - limit);
    if (da <= 0) kept.add(a);
    if ((da < 0) != (db < 0) && da != db) kept.add(a + (b - a) * (da / (da - db)));
  }
  return kept;
}

}  // namespace

std::pair<double, double> xSpanInView(const Eigen::Isometry3d& T_world_camera, const Intrinsics& k, double far_m,
                                      const BoundingBox& bounds) {
  const Eigen::Vector3d apex = T_world_camera.translation();
  std::array<Eigen::Vector3d, 4> corners;
  const double px[4] = {0, double(k.width), double(k.width), 0}, py[4] = {0, 0, double(k.height), double(k.height)};
  for (int i = 0; i < 4; ++i) {
    corners[i] = T_world_camera * (far_m * Eigen::Vector3d((px[i] - k.cx) / k.fx, (py[i] - k.cy) / k.fy, 1.0));
  }
  std::array<Polygon, 5> faces;
  for (const Eigen::Vector3d& c : corners) faces[0].add(c);
  for (int i = 0; i < 4; ++i) {
    faces[i + 1].add(apex);
    faces[i + 1].add(corners[i]);
    faces[i + 1].add(corners[(i + 1) % 4]);
  }
  // Every vertex of the clipped pyramid lies on one of its own faces (the box's sides are all
  // parallel to x, so no three of them meet), so clipping each face finds them all.
  constexpr double kSlack = 1e-3;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (Polygon& face : faces) {
    for (int axis : {1, 2}) {
      face = clip(face, axis, 1.0, bounds.max[axis] + kSlack);
      face = clip(face, axis, -1.0, bounds.min[axis] - kSlack);
    }
    for (int i = 0; i < face.n; ++i) {
      x0 = std::min(x0, face.p[i].x());
      x1 = std::max(x1, face.p[i].x());
    }
  }
  return {x0 - kSlack, x1 + kSlack};
}

bool anyInView(const std::vector<Eigen::Vector3d>& corners, size_t first, size_t last,
               const Eigen::Isometry3d& T_camera_world, const Intrinsics& k, double near_m, double far_m) {
  const double left = (-1.0 - k.cx) / k.fx, right = (k.width + 1.0 - k.cx) / k.fx;
  const double top = (-1.0 - k.cy) / k.fy, bottom = (k.height + 1.0 - k.cy) / k.fy;
  for (size_t t = first; t < last; ++t) {
    int beyond[6] = {};
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d q = T_camera_world * corners[3 * t + c];
      beyond[0] += q.x() < left * q.z();
      beyond[1] += q.x() > right * q.z();
      beyond[2] += q.y() < top * q.z();
      beyond[3] += q.y() > bottom * q.z();
      beyond[4] += q.z() < near_m;
      beyond[5] += q.z() > far_m;
    }
    if (std::none_of(beyond, beyond + 6, [](int n) { return n == 3; })) return true;
  }
  return false;
}

}  // namespace tunnelsim::render
