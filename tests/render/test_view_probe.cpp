#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "render/lamp_field.hpp"
#include "render/renderer.hpp"
#include "render/view_probe.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/world/trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::render {
namespace {

constexpr double kFocalPx = 2666.67 / 4;  // the 64² render of 16 mm over 6 µm pixels binned 4×4

Eigen::Isometry3d facing(sim::Facing surface, const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sim::Trajectory::restRotation(surface);
  T.translation() = position;
  return T;
}

TEST(ViewProbe, EachRayMeetsWhatTheScenesOwnRaycastMeets) {
  // The probe's rays against the lidar's raycast (Möller–Trumbore over the whole scene): the
  // same material, depth and surface coordinates, square on to each surface, looking along
  // the tunnel (three materials in one view), and tilted across a corner.
  const Scene scene = test::passengerTunnelScene();
  std::vector<Eigen::Vector3d> corners;
  std::vector<Eigen::Vector2d> surface;
  for (const Vertex& v : scene.vertices()) {
    corners.push_back(v.p_world);
    surface.push_back(v.surface_m);
  }
  std::vector<std::pair<size_t, size_t>> every;
  for (const MaterialSpan& s : scene.index().spans) every.emplace_back(s.first, s.first + s.count);
  const ProbeTriangles triangles{corners, surface, scene.index().spans, every};
  Eigen::Isometry3d along = Eigen::Isometry3d::Identity();
  along.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z along +x, x to −y, y down
  along.translation() = Eigen::Vector3d(20.0, 1.45, 1.55);  // (1.5, 1.5) puts a ray on the corner
  Eigen::Isometry3d corner = facing(sim::Facing::Floor, {12.0, 1.2, 1.0});
  corner.linear() = corner.linear() * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Intrinsics k = Intrinsics::centred(64, kFocalPx);
  constexpr int side = 16;
  for (const Eigen::Isometry3d& T : {facing(sim::Facing::Floor, {20.0, 0.1, 1.45}),
                                     facing(sim::Facing::Ceiling, {33.3, 0.0, 1.785}),
                                     facing(sim::Facing::LeftWall, {7.0, 1.0, 1.5}), along, corner}) {
    std::vector<float> probe(4 * side * side);
    const ProbedPoints points = probeView(triangles, T, k, 0.02, 500.0, side, probe.data());
    int hits = 0;
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        const Eigen::Vector3d ray((((x + 0.5) * 4) - k.cx) / k.fx, (((y + 0.5) * 4) - k.cy) / k.fy, 1.0);
        const auto hit = scene.raycast(T.translation(), T.linear() * ray);
        const float* p = &probe[4 * (y * side + x)];
        if (!hit) {  // out of the tunnel's open end
          EXPECT_EQ(p[3], 0.f);
          continue;
        }
        EXPECT_EQ(p[3], float(hit->material + 1));
        EXPECT_NEAR(p[2], hit->distance_m / ray.norm(), 1e-5);
        EXPECT_NEAR(p[0], hit->surface_m.x() - T.translation().x(), 1e-5);
        EXPECT_NEAR(p[1], hit->surface_m.y(), 1e-5);
        ++hits;
      }
    }
    EXPECT_EQ(points.hits, hits);
  }
  // Where the rays met the floor from 1.45 m: the view's centre below the camera, its corners
  // the image's half-diagonal away (less the half cell the outermost rays sit inside it).
  std::vector<float> probe(4 * side * side);
  const ProbedPoints floor = probeView(triangles, facing(sim::Facing::Floor, {20.0, 0.1, 1.45}), k, 0.02, 500.0,
                                       side, probe.data());
  EXPECT_NEAR(floor.centroid.z(), -1.45, 1e-9);
  EXPECT_NEAR(floor.centroid.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(floor.radius_m, std::sqrt(2.0) * 1.45 * 30.0 / kFocalPx, 1e-6);
  EXPECT_THROW(probeView(triangles, facing(sim::Facing::Floor, {20.0, 0.1, 1.45}), k, 0.02, 500.0, 33, probe.data()),
               std::invalid_argument)
      << "more rays than it holds";
}

Eigen::Vector3d exactDiffuse(const std::vector<Eigen::Vector3d>& lamps, const Eigen::Vector3d& p) {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& l : lamps) w += (l - p) / std::pow((l - p).norm(), 3);
  return w;
}

TEST(LampField, ErrsByNoMoreThanItsToleranceOverTheView) {
  // Lamps 6–24 m along a ceiling 2.85 m over a floor view 0.1 m in radius: the linear field
  // is within 10⁻³ of the exact sum over the whole view, and the bound is what keeps the
  // close lamp out of it.
  const Eigen::Vector3d p0(0.0, 0.0, -1.45);  // the view's centre, from the camera
  constexpr double radius = 0.1, tolerance = 1e-3;
  std::vector<Eigen::Vector3d> lamps;
  LampField field;
  for (double x : {-12.0, -6.5, 6.5, 13.0, 19.5}) {
    const Eigen::Vector3d lamp(x, 0.0, 1.4);
    ASSERT_TRUE(joinsField((lamp - p0).norm(), radius, tolerance));
    lamps.push_back(lamp);
    field.add(lamp, p0);
  }
  EXPECT_EQ(field.lamps, 5);
  EXPECT_FALSE(joinsField((Eigen::Vector3d(1.0, 0.0, 1.4) - p0).norm(), radius, tolerance));
  EXPECT_FALSE(joinsField(10.0, radius, 0.0)) << "tolerance 0: none joins";
  double worst = 0;
  for (double a = 0; a < 2 * M_PI; a += 0.25) {
    for (double r : {0.0, 0.5 * radius, radius}) {
      const Eigen::Vector3d p = p0 + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      const Eigen::Vector3d exact = exactDiffuse(lamps, p);
      worst = std::max(worst, (field.at(p) - exact).norm() / exact.norm());
    }
  }
  EXPECT_LT(worst, tolerance);
  EXPECT_GT(worst, tolerance / 100) << "a first-order field, not the exact sum";
}

TEST(LampField, DrawsTheFrameTheFarLampsDrawOneByOne) {
  // The floor under the passenger tunnel's lamps, mid-way between two: with the far lamps as
  // one field the frame is the frame each drawn per pixel, to 10⁻⁴ of every pixel.
  const Scene scene = test::passengerTunnelScene();
  const Lighting light{0.0, {}, std::nullopt};
  const Intrinsics k = Intrinsics::centred(64, kFocalPx);
  Renderer field(scene, k, 0.02, 500.0, GlBackend::Auto, true),
      each(scene, k, 0.02, 500.0, GlBackend::Auto, true, 0.0);
  for (double x : {22.0, 25.0, 30.5}) {
    const Eigen::Isometry3d T = facing(sim::Facing::Floor, {x, 0.1, 1.45});
    const cv::Mat a = field.render(T, light).radiance, b = each.render(T, light).radiance;
    cv::Mat relative;
    cv::divide(cv::abs(a - b), b, relative);
    double worst = 0;
    cv::minMaxLoc(relative, nullptr, &worst);
    EXPECT_LT(worst, 1e-4) << "at x = " << x;
    EXPECT_GT(cv::norm(a, b, cv::NORM_INF), 0.0) << "the two draw it differently";
  }
}

}  // namespace
}  // namespace tunnelsim::render
