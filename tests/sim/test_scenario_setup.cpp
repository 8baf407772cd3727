// What a scenario needs before its first frame: a surface in the facing direction, placed at
// the standoff, and a clear word when the tunnel has none there.
#include <gtest/gtest.h>

#include "sim/config/scenario_yaml.hpp"
#include "sim/module/lidar_target.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim {
namespace {

/// A newcomer's tunnel: a dry concrete pipe 3.5 m across.
sim::ScenarioConfig circularPipe(sim::Facing facing) {
  const std::string yaml = R"(
scene:
  tunnel: {shape: circular, width_m: 3.5, height_m: 3.5, length_m: 30}
  surfaces: {floor: concrete, walls: concrete, ceiling: concrete}
  materials:
    concrete: {albedo: 0.35, contrast: 0.4, grain_m: 0.0005, octaves: 7}
trajectory: {standoff_m: 1.0, start_x_m: 2, distance_m: 0.2}
)";
  sim::ScenarioConfig c = sim::loadScenarioText(yaml, "pipe.yaml", ".");
  c.trajectory.facing = facing;
  return c;
}

TEST(ScenarioSetup, EveryFacingOfADryCircularPipeFindsItsSurfaceAtTheStandoff) {
  // The pipe's facets once met at a seam straight below the axis, where a ray slipped through.
  for (sim::Facing facing : {sim::Facing::Floor, sim::Facing::LeftWall, sim::Facing::RightWall, sim::Facing::Ceiling}) {
    const sim::ScenarioConfig config = circularPipe(facing);
    const sim::Scenario scenario(config);
    const render::Scene scene = render::buildScene(config.scene);
    const Eigen::Isometry3d T = scenario.trajectory().T_world_camera(0);
    EXPECT_NEAR(sim::rangeAlong(scene, T, Eigen::Vector3d::Zero()), 1.0, 0.01) << int(facing);
  }
}

TEST(ScenarioSetup, AFacingWithNoSurfaceNamesWhatTheTunnelOffersFromThere) {
  sim::ScenarioConfig config = circularPipe(sim::Facing::LeftWall);
  config.trajectory.lateral_offset_m = 5.0;  // outside the pipe: only its far side is in reach
  try {
    const sim::Scenario scenario(config);
    FAIL() << "a path outside the pipe was accepted";
  } catch (const sim::ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trajectory.facing: left_wall: no surface that way"), std::string::npos) << what;
    EXPECT_NE(what.find("this tunnel offers right_wall (concrete, 3.25 m away)"), std::string::npos) << what;
    EXPECT_EQ(what.find("floor ("), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tunnelsim
