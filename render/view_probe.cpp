#include "render/view_probe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tunnelsim::render {

namespace {

/// A triangle in the camera frame, ready for rays from the camera's centre: a ray d meets it
/// where its barycentric weights are (d·(b×c), d·(c×a), d·(a×b)) / their sum, all ≥ 0, at
/// t = a·(b×c) / that sum (d's z is 1, so t is the depth).
struct CameraTriangle {
  Eigen::Vector3d k[3];
  double volume;
};

CameraTriangle inCamera(const Eigen::Vector3d (&p)[3]) {
  CameraTriangle t{{p[1].cross(p[2]), p[2].cross(p[0]), p[0].cross(p[1])}, 0.0};
  t.volume = p[0].dot(t.k[0]);
  return t;
}

/// The pyramid of the probe's rays (through the outermost cells' centres) between the depths:
/// a triangle wholly beyond one of its faces meets none of them. Each face is a plane through
/// the camera (or a depth), so the test is exact whatever side of the camera a corner is on.
struct RayBounds {
  double x_min, x_max, y_min, y_max, near_m, far_m;
  bool misses(const Eigen::Vector3d (&p)[3]) const {
    const auto all = [&](auto beyond) { return beyond(p[0]) && beyond(p[1]) && beyond(p[2]); };
    return all([&](const Eigen::Vector3d& q) { return q.x() < x_min * q.z(); }) ||
           all([&](const Eigen::Vector3d& q) { return q.x() > x_max * q.z(); }) ||
           all([&](const Eigen::Vector3d& q) { return q.y() < y_min * q.z(); }) ||
           all([&](const Eigen::Vector3d& q) { return q.y() > y_max * q.z(); }) ||
           all([&](const Eigen::Vector3d& q) { return q.z() < near_m; }) ||
           all([&](const Eigen::Vector3d& q) { return q.z() > far_m; });
  }
};

}  // namespace

ProbedPoints probeView(const ProbeTriangles& triangles, const Eigen::Isometry3d& T_world_camera, const Intrinsics& k,
                       double near_m, double far_m, int side, float* probe) {
  if (side < 1 || side * side > kMaxProbeCells) throw std::invalid_argument("probeView: side out of range");
  const int cells = side * side;
  std::fill(probe, probe + 4 * cells, 0.f);
  // The rays through the cells' centres, and the nearest depth each has met so far (on the
  // stack: this runs every frame).
  std::array<Eigen::Vector2d, kMaxProbeCells> rays;
  std::array<double, kMaxProbeCells> nearest;
  std::fill(nearest.begin(), nearest.begin() + cells, std::numeric_limits<double>::infinity());
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      rays[y * side + x] = probeRay(x, y, side, k);
    }
  }
  const Eigen::Vector3d camera = T_world_camera.translation();
  const Eigen::Matrix3d R_camera_world = T_world_camera.linear().transpose();
  const RayBounds bounds{rays[0].x(), rays[cells - 1].x(), rays[0].y(), rays[cells - 1].y(), near_m, far_m};
  for (size_t s = 0; s < triangles.spans.size(); ++s) {
    const float material = float(triangles.spans[s].material + 1);
    for (size_t t = triangles.in_view[s].first; t < triangles.in_view[s].second; ++t) {
      Eigen::Vector3d p[3];
      for (int c = 0; c < 3; ++c) p[c] = R_camera_world * (triangles.corners[3 * t + c] - camera);
      if (bounds.misses(p)) continue;
      const CameraTriangle tri = inCamera(p);
      for (int i = 0; i < cells; ++i) {
        const Eigen::Vector2d& d = rays[i];
        double w[3];
        for (int c = 0; c < 3; ++c) w[c] = tri.k[c].x() * d.x() + tri.k[c].y() * d.y() + tri.k[c].z();
        const double sum = w[0] + w[1] + w[2];
        if (sum == 0 || std::any_of(w, w + 3, [&](double wc) { return wc * sum < 0; })) continue;
        const double depth = tri.volume / sum;
        if (depth < near_m || depth > far_m || depth >= nearest[i]) continue;
        nearest[i] = depth;
        Eigen::Vector2d surface = Eigen::Vector2d::Zero();
        for (int c = 0; c < 3; ++c) surface += w[c] / sum * triangles.surface_m[3 * t + c];
        float* out = probe + 4 * i;
        out[0] = float(surface.x() - camera.x());
        out[1] = float(surface.y());
        out[2] = float(depth);
        out[3] = material;
      }
    }
  }
  // Where the hits lie, for what is worked out once for the whole view (render/lamp_field.hpp).
  ProbedPoints points;
  const auto hit = [&](int i) {
    return Eigen::Vector3d(T_world_camera.linear() * (nearest[i] * Eigen::Vector3d(rays[i].x(), rays[i].y(), 1.0)));
  };
  for (int i = 0; i < cells; ++i) {
    if (!std::isfinite(nearest[i])) continue;
    points.centroid += hit(i);
    ++points.hits;
  }
  if (points.hits == 0) return points;
  points.centroid /= double(points.hits);
  for (int i = 0; i < cells; ++i) {
    if (std::isfinite(nearest[i])) points.radius_m = std::max(points.radius_m, (hit(i) - points.centroid).norm());
  }
  return points;
}

}  // namespace tunnelsim::render
