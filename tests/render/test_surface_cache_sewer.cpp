// The surface cache where the sewer needs it: the pipe's curved wall and crown, an oblique view,
// and moving water (its texture static in its own coordinates, two phases of it where it
// shears). Each with the flat floor's promise: at one sample per binned pixel the frame is what
// rendering every native pixel and binning gives, as close as the flat cache comes there.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "render/renderer.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/world/trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::render {
namespace {

constexpr double kFocalPx = 2666.67;  // 16 mm over 6 µm pixels

Scene sewer() { return buildScene(sim::loadSceneOptions(test::sourcePath("scenes/dtss_sewer.yaml"))); }

/// The camera at `p` facing `facing`, turned `tilt_deg` about its own y (looking ahead).
Eigen::Isometry3d looking(sim::Facing facing, const Eigen::Vector3d& p, double tilt_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = sim::Trajectory::restRotation(facing) *
               Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = p;
  return T;
}

/// The module's two LEDs beside the lens.
Lighting leds(const Eigen::Isometry3d& T) {
  Lighting l{0.0, {}, std::nullopt};
  for (double y : {-0.04, 0.04}) l.spots.push_back({T * Eigen::Vector3d(0, y, 0), T.linear().col(2), 0.3, 1.0});
  return l;
}

/// The 64² frame drawn at `samples` per binned pixel (binned back to 64²) at time t.
cv::Mat binned(const Scene& scene, int samples, bool cache, const Eigen::Isometry3d& T, const Lighting& light,
               double t) {
  const int side = 64 * samples;
  Renderer renderer(scene, Intrinsics::centred(side, kFocalPx * side / 256.0), 0.02, 500.0, GlBackend::Auto, cache);
  renderer.render(T, light, t - 0.01);  // the cache baked on the way in, as in a run
  const cv::Mat radiance = renderer.render(T, light, t).radiance;
  cv::Mat out;
  cv::resize(radiance, out, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  return out;
}

struct Errors {
  double cached, two_by_two, plain;
};
/// Each way of drawing the view against every native pixel rendered and binned.
Errors against(const Scene& scene, const Eigen::Isometry3d& T, const Lighting& light, double t) {
  const cv::Mat reference = binned(scene, 4, false, T, light, t);
  return {test::rmsInReferenceStds(binned(scene, 1, true, T, light, t), reference),
          test::rmsInReferenceStds(binned(scene, 2, false, T, light, t), reference),
          test::rmsInReferenceStds(binned(scene, 1, false, T, light, t), reference)};
}

/// The flat cache's promise (SurfaceCache.ABinnedPixelOfTheCacheIsWhatEveryNativePixelBinnedGives:
/// 0.20 of the texture's std there): no further from every native pixel than that, and no worse
/// than 2×2 plain samples. Under diffuse light alone, where the texture is all the image has,
/// well below one plain sample too (so the cache served the view); under the LEDs the glints
/// the module's own lights put on a glaze or on water, drawn per pixel either way, are most of it.
void expectTheFlatCachesPromise(const Scene& scene, const Eigen::Isometry3d& T, double t, const char* view) {
  const Errors diffuse = against(scene, T, Lighting{1.0, {}, std::nullopt}, t);
  EXPECT_LT(diffuse.cached, 0.25) << view;
  EXPECT_LT(diffuse.cached, diffuse.two_by_two + 0.03) << view << ": 2×2 plain samples give " << diffuse.two_by_two;
  EXPECT_LT(diffuse.cached, 0.7 * diffuse.plain) << view << ": one plain sample gives " << diffuse.plain;
  const Errors lit = against(scene, T, leds(T), t);
  EXPECT_LT(lit.cached, 0.25) << view << " under the LEDs";
  EXPECT_LT(lit.cached, lit.two_by_two + 0.03) << view << " under the LEDs: 2×2 plain samples give " << lit.two_by_two;
  ::testing::Test::RecordProperty(
      view, ::testing::PrintToString(std::vector<double>{diffuse.cached, diffuse.two_by_two, diffuse.plain, lit.cached,
                                                         lit.two_by_two, lit.plain}));
}

TEST(SurfaceCacheSewer, ThePipesWallAndCrownAreDrawnAsEveryNativePixelBinned) {
  const Scene scene = sewer();
  expectTheFlatCachesPromise(scene, looking(sim::Facing::LeftWall, {20.3, 1.5, 3.0}), 1.0, "the wall");
  expectTheFlatCachesPromise(scene, looking(sim::Facing::Ceiling, {20.3, 0.0, 4.5}), 1.0, "the crown");
}

TEST(SurfaceCacheSewer, AnObliqueViewIsDrawnAsEveryNativePixelBinned) {
  const Scene scene = sewer();
  expectTheFlatCachesPromise(scene, looking(sim::Facing::LeftWall, {20.3, 1.5, 3.0}, 30.0), 1.0,
                             "the wall 30° off square");
}

TEST(SurfaceCacheSewer, MovingWaterIsDrawnAsEveryNativePixelBinned) {
  // On the centre line the water moves as one; 1.2 m out it is slower than there, and its
  // texture is two phases drifting apart (render/water.hpp), each with its own cache.
  const Scene scene = sewer();
  for (double t : {1.0, 1.7}) {  // the phases' weights 0.5/0.5 and 0.2/0.8
    expectTheFlatCachesPromise(scene, looking(sim::Facing::Floor, {20.3, 0.0, 2.1}), t, "on the centre line");
    expectTheFlatCachesPromise(scene, looking(sim::Facing::Floor, {20.3, 1.2, 2.1}), t, "1.2 m off it");
  }
}

}  // namespace
}  // namespace tunnelsim::render
