// A GL workspace keeps a context, its programs and the surface cache's targets from one
// renderer to the next (a batch worker's runs): nothing a renderer draws may depend on what
// the workspace drew before.
#include <gtest/gtest.h>

#include <vector>

#include "render/gl_workspace.hpp"
#include "render/renderer.hpp"
#include "sim/world/trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::render {
namespace {

constexpr double kFocalPx = 2666.67 / 4;  // the 16 mm lens at one sample per binned pixel

/// A walk along the floor 1.4 m below, its LEDs on: 20 frames 5 mm apart, through the first bakes.
std::vector<cv::Mat> walk(const Scene& scene, GlWorkspace* workspace, double x0) {
  Renderer renderer(scene, Intrinsics::centred(64, kFocalPx), 0.02, 500.0, GlBackend::Auto, true,
                    Renderer::kLampFieldTolerance, workspace);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 20; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = sim::Trajectory::restRotation(sim::Facing::Floor);
    T.translation() = Eigen::Vector3d(x0 + 0.005 * k, 0.1, 1.4);
    Lighting light{0.01, {}, std::nullopt};
    for (double y : {-0.04, 0.04}) light.spots.push_back({T * Eigen::Vector3d(0, y, 0), T.linear().col(2), 0.2, 1.0});
    frames.push_back(renderer.render(T, light).radiance.clone());
  }
  return frames;
}

TEST(GlWorkspace, ARunDrawsTheSameFramesWhateverTheWorkspaceDrewBefore) {
  const Scene venue = test::passengerTunnelScene();
  const Scene other = buildScene(sim::loadSceneOptions(test::sourcePath("scenes/concrete_tunnel.yaml")));
  const std::vector<cv::Mat> alone = walk(venue, nullptr, 20.0);
  GlWorkspace workspace;
  walk(other, &workspace, 7.0);   // other materials, other bakes in the same targets
  walk(venue, &workspace, 31.0);  // the same materials elsewhere: the same programs, other uniforms
  const std::vector<cv::Mat> after = walk(venue, &workspace, 20.0);
  for (size_t k = 0; k < alone.size(); ++k) EXPECT_EQ(cv::norm(alone[k], after[k], cv::NORM_INF), 0.0) << k;
}

TEST(GlWorkspace, KeepsItsProgramsAndTargetsForTheNextRenderer) {
  const Scene venue = test::passengerTunnelScene();
  GlWorkspace workspace;
  walk(venue, &workspace, 20.0);
  const int programs = workspace.programsLinked(), targets = workspace.targetsMade();
  EXPECT_GT(programs, 0);
  EXPECT_GT(targets, 0);
  walk(venue, &workspace, 20.0);  // the same lights and materials: the same programs
  EXPECT_EQ(workspace.programsLinked(), programs);
  EXPECT_EQ(workspace.targetsMade(), targets);
}

TEST(GlWorkspace, DrawsForOneRendererAtATime) {
  const Scene venue = test::passengerTunnelScene();
  GlWorkspace workspace;
  const Intrinsics k = Intrinsics::centred(64, kFocalPx);
  Renderer first(venue, k, 0.02, 500.0, GlBackend::Auto, true, Renderer::kLampFieldTolerance, &workspace);
  EXPECT_THROW(Renderer(venue, k, 0.02, 500.0, GlBackend::Auto, true, Renderer::kLampFieldTolerance, &workspace),
               GlError);
}

}  // namespace
}  // namespace tunnelsim::render
