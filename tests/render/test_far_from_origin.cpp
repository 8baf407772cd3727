#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/renderer.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/world/trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::render {
namespace {

// A sewer is kilometres long: the surface 5 km down it must look and move as it does at its
// start. In float world coordinates it did not (half a millimetre steps there, a quarter of a
// PX4Flow pixel's footprint, for a texture whose grain is 1.5 mm).

constexpr double kFocalPx = 2666.67;  // 16 mm over 6 µm pixels
constexpr double kHeight = 1.45;      // camera over the floor

/// The field venue's textured concrete floor (and flowing water under the same texture), in a
/// tunnel 40 km long (the DTSS's trunk sewer is 48.7 km).
Scene longTunnel(double flow_mps = 0.0) {
  SceneOptions o = sim::loadSceneOptions(test::sourcePath("scenes/passenger_tunnel.yaml"));
  o.tunnel.length_m = 40010;
  o.tunnel.segment_m = 10;  // a straight tunnel: long triangles cost nothing in accuracy
  render::Material& floor = o.materials.at(o.surfaces.floor);
  floor.flow_mps = flow_mps;
  floor.worn_fraction = 0;  // nothing but the grain, the same everywhere at the view's scale
  floor.octaves = 3;
  o.lamps.spacing_m = 0;
  return buildScene(o);
}

Eigen::Isometry3d overTheFloor(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sim::Trajectory::restRotation(sim::Facing::Floor);
  T.translation() = Eigen::Vector3d(x, 0.1, kHeight);
  return T;
}

/// One LED beside the lens, as the module carries it.
Lighting led(const Eigen::Isometry3d& T) {
  SpotLight s;
  s.p_world = T * Eigen::Vector3d(0, 0.04, 0);
  s.axis_world = T.linear().col(2);
  s.intensity_w_sr = 0.2;
  return {0.0, {s}, std::nullopt};
}

/// Uniform light: the image is the texture alone, so a step of the surface is a pure shift.
const Lighting kAmbient{1.0, {}, std::nullopt};

struct TextureStats {
  double contrast;   ///< std / mean of the radiance
  double sharpness;  ///< mean |horizontal difference| / mean: what the finest grain adds
};

TextureStats statsOf(const cv::Mat& radiance) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(radiance, mean, stddev);
  cv::Mat dx;
  cv::absdiff(radiance.colRange(1, radiance.cols), radiance.colRange(0, radiance.cols - 1), dx);
  return {stddev[0] / mean[0], cv::mean(dx)[0] / mean[0]};
}

/// The image motion between two views (px along image x), by windowed phase correlation.
double shiftPx(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat a64, b64, window;
  a.convertTo(a64, CV_64F);
  b.convertTo(b64, CV_64F);
  cv::createHanningWindow(window, a.size(), CV_64F);
  return cv::phaseCorrelate(a64, b64, window).x;
}

TEST(FarFromTheOrigin, TheFloorHasTheSameTexture5And40KilometresDownTheTunnel) {
  const Scene scene = longTunnel();
  Renderer renderer(scene, Intrinsics::centred(256, kFocalPx));
  // Texture statistics vary from place to place: their range over the first metres is the
  // yardstick (sharpness 0.126–0.131), and 5 and 40 km down they must fall inside it. In float
  // world coordinates the grain washed out: 0.117 5 km down, 0.077 40 km down.
  double contrast[2] = {1e9, 0}, sharpness[2] = {1e9, 0};
  for (double x = 1.0; x <= 8.0; x += 1.0) {
    const TextureStats s = statsOf(renderer.render(overTheFloor(x), kAmbient).radiance);
    contrast[0] = std::min(contrast[0], s.contrast), contrast[1] = std::max(contrast[1], s.contrast);
    sharpness[0] = std::min(sharpness[0], s.sharpness), sharpness[1] = std::max(sharpness[1], s.sharpness);
  }
  for (double x : {5000.0, 40000.0}) {
    const TextureStats far = statsOf(renderer.render(overTheFloor(x), kAmbient).radiance);
    EXPECT_GT(far.contrast, 0.95 * contrast[0]) << x;
    EXPECT_LT(far.contrast, 1.05 * contrast[1]) << x;
    EXPECT_GT(far.sharpness, 0.95 * sharpness[0]) << x;
    EXPECT_LT(far.sharpness, 1.05 * sharpness[1]) << x;
  }
}

TEST(FarFromTheOrigin, ASubMillimetreStepMovesTheImageAsMuch5KilometresDown) {
  // 1.1 mm at 1.45 m is 2.02 px: what the flow sensor measures, frame to frame (in float
  // world coordinates, 1.39 px 5 km down).
  const Scene scene = longTunnel();
  Renderer renderer(scene, Intrinsics::centred(256, kFocalPx));
  const double step = 1.1e-3, expected = step * kFocalPx / kHeight;
  for (double x : {1.0, 5000.0}) {
    const cv::Mat a = renderer.render(overTheFloor(x), kAmbient).radiance;
    const cv::Mat b = renderer.render(overTheFloor(x + step), kAmbient).radiance;
    EXPECT_NEAR(std::abs(shiftPx(a, b)), expected, 0.03) << "at x = " << x;
  }
}

TEST(FarFromTheOrigin, WaterThatHasFlowedForAnHourStillMovesSmoothly) {
  // The texture of water flowing at 1.5 m/s has travelled 5.4 km after an hour; 1.1 mm more
  // of its flow moves the image by the same 2.02 px as at its start (1.70 px in float).
  const Scene scene = longTunnel(1.5);
  Renderer renderer(scene, Intrinsics::centred(256, kFocalPx));
  const double step = 1.1e-3, expected = step * kFocalPx / kHeight;
  const Eigen::Isometry3d T = overTheFloor(20.0);
  for (double t : {0.0, 3600.0}) {
    const cv::Mat a = renderer.render(T, kAmbient, t).radiance;
    const cv::Mat b = renderer.render(T, kAmbient, t + step / 1.5).radiance;
    EXPECT_NEAR(std::abs(shiftPx(a, b)), expected, 0.03) << "after " << t << " s";
  }
}

TEST(FarFromTheOrigin, DrawingOnlyTheTrianglesInViewChangesNoPixel) {
  // The renderer draws the triangles along the stretch its view pyramid spans; a 60 m tunnel
  // (all of it drawn) and the same tunnel 5 km long give identical pixels at x = 30 m, looking
  // down, across, and along the tunnel towards its far end.
  SceneOptions o = sim::loadSceneOptions(test::sourcePath("scenes/passenger_tunnel.yaml"));
  o.tunnel.length_m = 60;
  const Scene short_scene = buildScene(o);
  o.tunnel.length_m = 5010;
  const Scene long_scene = buildScene(o);
  Renderer a(short_scene, Intrinsics::centred(64, 300.0)), b(long_scene, Intrinsics::centred(64, 300.0));
  Eigen::Isometry3d along = overTheFloor(30.0);
  along.linear() = sim::Trajectory::restRotation(sim::Facing::Floor) *
                   Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // tilted towards −x
  for (const Eigen::Isometry3d& T : {overTheFloor(30.0), along}) {
    const RenderedView va = a.render(T, led(T)), vb = b.render(T, led(T));
    EXPECT_EQ(cv::norm(va.radiance, vb.radiance, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(va.depth_m, vb.depth_m, cv::NORM_INF), 0.0);
  }
  Eigen::Isometry3d across = Eigen::Isometry3d::Identity();
  across.linear() = sim::Trajectory::restRotation(sim::Facing::LeftWall);
  across.translation() = Eigen::Vector3d(30.0, 0.5, 1.5);
  EXPECT_EQ(cv::norm(a.render(across, {}).depth_m, b.render(across, {}).depth_m, cv::NORM_INF), 0.0);
}

TEST(FarFromTheOrigin, TheRaycastFindsTheSameSurfacesInAKilometresLongTunnel) {
  SceneOptions o = sim::loadSceneOptions(test::sourcePath("scenes/passenger_tunnel.yaml"));
  o.tunnel.length_m = 5010;
  const Scene scene = buildScene(o);
  const Eigen::Vector3d from(4000.3, 0.2, 1.0);
  EXPECT_NEAR(scene.raycast(from, {0, 0, -1})->distance_m, 1.0, 1e-9);
  EXPECT_NEAR(scene.raycast(from, {0, 0, 1})->distance_m, 2.0, 1e-9);
  EXPECT_NEAR(scene.raycast(from, {0, 1, 0})->distance_m, 1.8, 1e-9);
  EXPECT_FALSE(scene.raycast(from, {1, 0, 0}));  // the tunnel has no end wall
  const auto far = scene.raycast(from, {1, 0, -0.01});  // meets the floor 100 m on
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->distance_m, std::hypot(100.0, 1.0), 1e-6);
}

}  // namespace
}  // namespace tunnelsim::render
