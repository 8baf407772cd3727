#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "render/renderer.hpp"
#include "render/scene_export.hpp"
#include "sim/world/trajectory.hpp"

namespace tunnelsim::render {
namespace {

SceneOptions uniformTunnel() {
  SceneOptions o;
  Material plain;
  plain.albedo = 0.5;
  plain.contrast = 0.0;  // no texture: radiance is the lighting alone
  o.materials["plain"] = plain;
  o.surfaces = {"plain", "plain", "plain"};
  o.tunnel.length_m = 20;
  return o;
}

Eigen::Isometry3d lookingAt(sim::Facing facing, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sim::Trajectory::restRotation(facing);
  T.translation() = p;
  return T;
}

float centre(const cv::Mat& m) {
  // Mean of the four pixels around the principal point.
  return 0.25f * (m.at<float>(127, 127) + m.at<float>(127, 128) + m.at<float>(128, 127) + m.at<float>(128, 128));
}

TEST(Renderer, DepthAtTheCentreIsTheDistanceToTheSurface) {
  const Scene scene = buildScene(uniformTunnel());
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  for (double h : {0.3, 1.0, 2.2}) {
    const RenderedView v = renderer.render(lookingAt(sim::Facing::Floor, {5, 0.2, h}), {});
    EXPECT_NEAR(centre(v.depth_m), h, 1e-4) << h;
  }
  // Ceiling at 3 m, side wall at y = +2 m.
  EXPECT_NEAR(centre(renderer.render(lookingAt(sim::Facing::Ceiling, {5, 0, 1.2}), {}).depth_m), 1.8, 1e-4);
  EXPECT_NEAR(centre(renderer.render(lookingAt(sim::Facing::LeftWall, {5, 0.5, 1.5}), {}).depth_m), 1.5, 1e-4);
}

TEST(Renderer, DepthMatchesTheCpuRaycast) {
  const Scene scene = buildScene(uniformTunnel());
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  Eigen::Isometry3d T = lookingAt(sim::Facing::Floor, {5, 0.3, 1.0});
  T.linear() = T.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const RenderedView v = renderer.render(T, {});
  const auto hit = scene.raycast(T.translation(), T.linear().col(2));
  ASSERT_TRUE(hit);
  // The raycast measures along the ray; the depth image holds z, which on the axis is the same.
  EXPECT_NEAR(centre(v.depth_m), hit->distance_m, 1e-3);
  EXPECT_NEAR(hit->distance_m, 1.0 / std::cos(0.3), 1e-9);
}

TEST(Renderer, LedIrradianceFallsAsInverseSquare) {
  const Scene scene = buildScene(uniformTunnel());
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  auto radianceAt = [&](double h) {
    const Eigen::Isometry3d T = lookingAt(sim::Facing::Floor, {5, 0, h});
    SpotLight led;
    led.p_world = T.translation();
    led.axis_world = T.linear().col(2);
    led.intensity_w_sr = 2.0;
    return double(centre(renderer.render(T, {0.0, {led}}).radiance));
  };
  const double r1 = radianceAt(0.5), r2 = radianceAt(1.0), r3 = radianceAt(2.0);
  EXPECT_NEAR(r1 / r2, 4.0, 0.01);
  EXPECT_NEAR(r2 / r3, 4.0, 0.01);
  // Absolute: L = ρ/π · I / d² for a Lambertian surface on the beam axis.
  EXPECT_NEAR(r2, 0.5 / M_PI * 2.0 / 1.0, 1e-4);
}

TEST(Renderer, LedBeamAndIncidenceFollowCosines) {
  const Scene scene = buildScene(uniformTunnel());
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  // The light is 1 m straight above the floor point seen at the centre, its beam tilted by 40°:
  // that point is 40° off the beam axis and lit at normal incidence.
  const Eigen::Isometry3d T = lookingAt(sim::Facing::Floor, {5, 0, 1.0});
  SpotLight led;
  led.p_world = T.translation();
  const double tilt = 40 * M_PI / 180;
  led.axis_world = Eigen::Vector3d(std::sin(tilt), 0, -std::cos(tilt));
  led.cos_exponent = 3.0;
  const double r = centre(renderer.render(T, {0.0, {led}}).radiance);
  EXPECT_NEAR(r, 0.5 / M_PI * std::pow(std::cos(tilt), 3.0), 1e-4);
}

TEST(Renderer, AmbientLightIsUniformIrradiance) {
  const Scene scene = buildScene(uniformTunnel());
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  const RenderedView v = renderer.render(lookingAt(sim::Facing::Floor, {5, 0, 1.0}), {3.0, {}});
  double lo, hi;
  cv::minMaxLoc(v.radiance, &lo, &hi);
  EXPECT_NEAR(lo, 0.5 / M_PI * 3.0, 1e-5);
  EXPECT_NEAR(hi, 0.5 / M_PI * 3.0, 1e-5);
}

TEST(Renderer, TextureHasTheConfiguredContrastAndDoesNotRepeat) {
  SceneOptions o = uniformTunnel();
  o.materials["plain"].contrast = 0.3;
  o.materials["plain"].grain_m = 0.003;
  o.materials["plain"].octaves = 5;
  const Scene scene = buildScene(o);
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  const cv::Mat a = renderer.render(lookingAt(sim::Facing::Floor, {5, 0, 0.5}), {2.0, {}}).radiance;
  const cv::Mat b = renderer.render(lookingAt(sim::Facing::Floor, {15, 0, 0.5}), {2.0, {}}).radiance;
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_NEAR(sd[0] / mean[0], 0.3, 0.1);
  // Ten metres on, the texture is different (no tiling), though statistically alike.
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  EXPECT_GT(cv::mean(diff)[0], 0.1 * mean[0]);
}

TEST(Renderer, WeldSeamsRaiseARoundedBeadWhereTheSheetsMeet) {
  // A liner welded every 2 m along the tunnel: a 3 cm bead, 3 mm high, of a lighter albedo.
  SceneOptions o = uniformTunnel();
  Material& liner = o.materials["plain"];
  liner.seam_pitch_m = 2.0;
  liner.seam_albedo = 0.6;
  const Scene scene = buildScene(o);
  Renderer renderer(scene, Intrinsics::centred(256, 1000.0));
  const Eigen::Isometry3d T = lookingAt(sim::Facing::Floor, {4.0, 0.0, 0.5});  // over the seam at x = 4
  // The radiance along the image axis that runs along the tunnel, averaged across it.
  const bool x_along_columns = std::abs(T.linear().col(0).x()) > 0.5;
  auto alongTunnel = [&](const cv::Mat& image) {
    cv::Mat profile;
    cv::reduce(image, profile, x_along_columns ? 0 : 1, cv::REDUCE_AVG);
    return x_along_columns ? profile : cv::Mat(profile.t());
  };
  // Under uniform light the bead is its albedo across its width: 3 cm is 60 px from 0.5 m.
  const cv::Mat profile = alongTunnel(renderer.render(T, {1.0, {}}).radiance);
  const float flat = profile.at<float>(0, 5), bead = profile.at<float>(0, 128);
  EXPECT_NEAR(bead / flat, 0.6 / 0.5, 0.01);
  const int width = cv::countNonZero(profile > 0.5f * (flat + bead));
  EXPECT_NEAR(width, 60, 3);
  // A lamp low along the tunnel lights the bead's flank that faces it and shades the other: the
  // slope h·π/w at the flanks' middle (d = ±w/4) is 0.22, a 12.5° tilt.
  SpotLight lamp;
  lamp.p_world = {4.0 + 3.0, 0.0, 3.0 * std::tan(M_PI / 6)};  // 30° above the floor
  lamp.axis_world = (Eigen::Vector3d(4.0, 0, 0) - lamp.p_world).normalized();
  const cv::Mat row = alongTunnel(renderer.render(T, {0.0, {lamp}}).radiance);
  const double a = row.at<float>(0, 128 - 15), b = row.at<float>(0, 128 + 15);
  const double flat_lit = 0.5 * (row.at<float>(0, 128 - 45) + row.at<float>(0, 128 + 45));
  const double tilt = std::atan(0.003 * M_PI / 0.03 * std::sin(M_PI / 4));
  const double brighter = std::max(a, b) / flat_lit, darker = std::min(a, b) / flat_lit;
  // Lambert at 60° from the normal: cos(60° − tilt)/cos 60° and cos(60° + tilt)/cos 60°, times the albedo.
  EXPECT_NEAR(brighter, 1.2 * std::cos(M_PI / 3 - tilt) / std::cos(M_PI / 3), 0.08);
  EXPECT_NEAR(darker, 1.2 * std::cos(M_PI / 3 + tilt) / std::cos(M_PI / 3), 0.08);
}

TEST(Scene, LoadsAMeshThroughAssimp) {
  const std::filesystem::path obj = std::filesystem::temp_directory_path() / "tunnelsim_floor.obj";
  std::ofstream(obj) << "o FloorMesh\nusemtl Floor\nv 0 -2 0\nv 20 -2 0\nv 20 2 0\nv 0 2 0\nf 1 2 3\nf 1 3 4\n";
  SceneOptions o = uniformTunnel();
  o.mesh.file = obj.string();
  o.mesh.materials["FloorMesh"] = "plain";
  const Scene scene = buildScene(o);
  EXPECT_EQ(scene.vertices().size(), 6u);
  EXPECT_EQ(scene.materialNames(), std::vector<std::string>{"plain"});
  Renderer renderer(scene, Intrinsics::centred(256, 2666.67));
  EXPECT_NEAR(centre(renderer.render(lookingAt(sim::Facing::Floor, {5, 0, 0.8}), {}).depth_m), 0.8, 1e-4);

  o.mesh.materials.clear();
  try {
    buildScene(o);
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("has no entry under mesh.materials"), std::string::npos);
  }
}

TEST(Scene, ExportedTunnelLoadsBackWithTheSameGeometry) {
  SceneOptions o = uniformTunnel();
  o.tunnel.shape = TunnelShape::Circular;
  o.tunnel.width_m = 6;
  const Scene original = buildScene(o);
  for (const char* ext : {".obj", ".glb"}) {
    const std::string path = (std::filesystem::temp_directory_path() / (std::string("tunnelsim_export") + ext)).string();
    exportScene(original, path);
    SceneOptions back = o;
    back.mesh.file = path;
    back.mesh.default_material = "plain";
    back.mesh.axis_height_m = 3.0;
    const Scene loaded = buildScene(back);
    EXPECT_EQ(loaded.vertices().size(), original.vertices().size()) << ext;
    for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0.6, 0.8), Eigen::Vector3d(0, -1, 0)}) {
      const auto a = original.raycast({7, 0.2, 3.0}, dir), b = loaded.raycast({7, 0.2, 3.0}, dir);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->distance_m, b->distance_m, 1e-5) << ext;
    }
  }
  EXPECT_THROW(exportScene(original, "/tmp/x.xyz"), SceneError);
}

TEST(Scene, HorseshoeArchHasTheRightCrownAndWalls) {
  SceneOptions o = uniformTunnel();
  o.tunnel.shape = TunnelShape::Horseshoe;
  o.tunnel.width_m = 4;
  o.tunnel.height_m = 3.5;  // walls to 1.5 m, arch of radius 2 above
  const Scene scene = buildScene(o);
  const auto up = scene.raycast({5, 0, 1}, {0, 0, 1});
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->distance_m, 2.5, 0.01);  // faceted arch: within the facet sagitta
  const auto side = scene.raycast({5, 0, 1}, {0, 1, 0});
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance_m, 2.0, 1e-9);
}

}  // namespace
}  // namespace tunnelsim::render

namespace tunnelsim::render {
namespace {

/// Every lighting and material feature at once: textured, relieved, glazed, tiled, wet.
SceneOptions everythingTunnel() {
  SceneOptions o = uniformTunnel();
  Material m;
  m.contrast = 0.3;
  m.relief_m = 0.0004;
  m.specular = 0.05;
  m.roughness = 0.1;
  m.tile_size_m = 0.15;
  m.wet_fraction = 0.3;
  o.materials["plain"] = m;
  o.lamps.spacing_m = 6.0;
  o.lamps.z_m = 2.8;
  return o;
}

TEST(Renderer, OsMesaAndEglDrawTheSameFrames) {
  const Scene scene = buildScene(everythingTunnel());
  const Intrinsics k = Intrinsics::centred(128, 1333.33);
  Renderer osmesa(scene, k, 0.02, 500.0, GlBackend::OsMesa);
  std::unique_ptr<Renderer> egl;
  try {
    egl = std::make_unique<Renderer>(scene, k, 0.02, 500.0, GlBackend::Egl);
  } catch (const GlError& e) {
    GTEST_SKIP() << "no EGL context here: " << e.what();
  }
  EXPECT_EQ(osmesa.backend(), GlBackend::OsMesa);
  EXPECT_EQ(egl->backend(), GlBackend::Egl);
  SpotLight led;
  led.intensity_w_sr = 2.0;
  Projector laser;
  laser.power_w = 0.002;
  for (sim::Facing facing : {sim::Facing::Floor, sim::Facing::LeftWall, sim::Facing::Ceiling}) {
    const Eigen::Isometry3d T = lookingAt(facing, {7.3, 0.3, 1.4});
    led.p_world = T * Eigen::Vector3d(0, 0.04, 0);
    led.axis_world = T.linear().col(2);
    laser.T_world_projector = T;
    const Lighting lighting{0.01, {led}, laser};
    const RenderedView a = osmesa.render(T, lighting), b = egl->render(T, lighting);
    RecordProperty("max_radiance_difference", std::to_string(cv::norm(a.radiance, b.radiance, cv::NORM_INF)));
    // Both are llvmpipe here, with the same programs: measured identical (max difference 0);
    // the bound allows float rounding for a driver that schedules differently.
    EXPECT_LE(cv::norm(a.radiance, b.radiance, cv::NORM_INF), 1e-6 * cv::norm(a.radiance, cv::NORM_INF));
    EXPECT_LE(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 1e-6);
    EXPECT_GT(cv::norm(a.radiance, cv::NORM_INF), 0.0);
  }
}

}  // namespace
}  // namespace tunnelsim::render
