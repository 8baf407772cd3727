// A flown path from a log, flown again: a walk's poses logged the way an autopilot logs a
// vehicle (north-east-down, body attitude) at 200 Hz must give back the walk, whatever heading
// the log was flown at; a yaw rate is the gyro's; and a scenario's bad log is a config error.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sim/config/scenario_yaml.hpp"
#include "sim/world/recorded_trajectory.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

using ::testing::HasSubstr;

/// A walk with every part of the gait, left wall faced.
Walk gaitedWalk() {
  TrajectoryOptions o;
  o.facing = Facing::LeftWall;
  o.distance_m = 3;
  o.speed_mps = 0.5;
  o.surge_fraction = 0.15, o.heave_amplitude_m = 0.01, o.sway_amplitude_m = 0.01;
  o.nod_amplitude_deg = 1, o.roll_amplitude_deg = 1;
  return Walk(o, {2, 0.5, 1});
}

/// Its poses as a log holds them at `rate_hz`, the whole path turned by `heading` about down.
estimator::FlownPath logged(const Trajectory& t, Facing facing, double rate_hz, double heading = 0) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  estimator::FlownPath path;
  for (int k = 0; k * (1.0 / rate_hz) <= t.duration_s() + 1e-9; ++k) {
    const double s = k / rate_hz;
    auto [p, a] = asLogged(int64_t(std::llround(s * 1e6)) + 5000000, t.T_world_camera(s), facing);
    const Eigen::Vector3d turned = turn * Eigen::Vector3d(p.x, p.y, p.z);
    p.x = turned.x(), p.y = turned.y(), p.z = turned.z();
    const Eigen::Quaterniond q(turn * Eigen::Quaterniond(a.q[0], a.q[1], a.q[2], a.q[3]).toRotationMatrix());
    a.q[0] = q.w(), a.q[1] = q.x(), a.q[2] = q.y(), a.q[3] = q.z();
    path.positions.push_back(p);
    path.attitudes.push_back(a);
  }
  return path;
}

double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

TEST(RecordedTrajectory, AWalkLoggedAt200HzFliesAgainAsTheWalk) {
  const Walk walk = gaitedWalk();
  const RecordedTrajectory again(logged(walk, Facing::LeftWall, 200), Facing::LeftWall, LogHeading::North,
                                 walk.T_world_camera(0).translation());
  EXPECT_NEAR(again.duration_s(), walk.duration_s(), 0.005);
  for (double t = 0.1; t < walk.duration_s() - 0.1; t += 0.37) {
    const Eigen::Isometry3d a = again.T_world_camera(t), w = walk.T_world_camera(t);
    EXPECT_LT((a.translation() - w.translation()).norm(), 1e-4) << t;    // the cubic between 5 ms samples, float32
    EXPECT_LT(angleBetween(a.linear(), w.linear()), 2e-5) << t;          // float32 quaternions, slerp
    EXPECT_LT((again.omega_camera(t) - walk.omega_camera(t)).norm(), 0.01) << t;  // rad/s
    EXPECT_NEAR(again.alongTrack(t), walk.alongTrack(t), 1e-4) << t;
  }
}

TEST(RecordedTrajectory, WhateverWayTheVehicleFlewItsTravelRunsAlongTheTunnel) {
  TrajectoryOptions o;
  o.distance_m = 3, o.speed_mps = 0.5, o.heave_amplitude_m = 0.01, o.nod_amplitude_deg = 1;  // no sway: travel is along x
  const Walk walk(o, {2, 0, 1});
  for (const double heading : {0.0, 0.5, -2.5}) {
    const RecordedTrajectory again(logged(walk, Facing::Floor, 200, heading), Facing::Floor, LogHeading::Travel,
                                   walk.T_world_camera(0).translation());
    EXPECT_NEAR(again.duration_s(), walk.duration_s(), 0.005);
    for (double t = 0.1; t < walk.duration_s() - 0.1; t += 0.37) {
      const Eigen::Isometry3d a = again.T_world_camera(t), w = walk.T_world_camera(t);
      EXPECT_LT((a.translation() - w.translation()).norm(), 1e-4) << heading << " " << t;
      EXPECT_LT(angleBetween(a.linear(), w.linear()), 2e-5) << heading << " " << t;  // float32 quaternions
      EXPECT_LT((again.omega_camera(t) - walk.omega_camera(t)).norm(), 0.01) << heading << " " << t;  // rad/s
      EXPECT_NEAR(again.alongTrack(t), walk.alongTrack(t), 1e-4) << heading << " " << t;
    }
    EXPECT_NEAR(again.alongTrack(again.duration_s()), 3.0, 1e-3);
  }
}

TEST(RecordedTrajectory, AYawRateIsTheGyrosRateAboutDown) {
  estimator::FlownPath path;
  const double rate = 0.2;  // rad/s, turning right (clockwise seen from above) as a positive yaw does
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k, yaw = rate * t;
    path.positions.push_back({int64_t(k) * 10000, 0.5 * t, 0, -1});
    path.attitudes.push_back({int64_t(k) * 10000, {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}});
  }
  const RecordedTrajectory flown(path, Facing::Floor, LogHeading::Travel, {0, 0, 1});
  // Level, heading north (the identity): the floor-facing camera at rest, looking down, x along the tunnel.
  EXPECT_TRUE(flown.T_world_camera(0).linear().isApprox(Trajectory::restRotation(Facing::Floor), 1e-12));
  // Facing the floor the camera's z is the body's down, so a yaw rate is +z.
  EXPECT_TRUE(flown.omega_camera(0.5).isApprox(Eigen::Vector3d(0, 0, rate), 1e-6)) << flown.omega_camera(0.5).transpose();
  EXPECT_NEAR(flown.speed(0.5), 0.5, 1e-9);
  EXPECT_NEAR(flown.T_world_camera(0.4).translation().z(), 1.0, 1e-12);  // 1 m up in the log, the start's height here
}

TEST(RecordedTrajectory, AScenarioNamesItsLogAndABadOneIsAConfigError) {
  const auto dir = test::freshTestDir("recorded");
  const auto scenario = [&](const std::string& trajectory) {
    std::ofstream(dir / "s.yaml") << "scene: " << test::sourcePath("scenes/concrete_tunnel.yaml") << "\ntrajectory: " << trajectory << "\n";
    try {
      loadScenario((dir / "s.yaml").string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(scenario("{carrier: recorded}"), HasSubstr("trajectory.log: expected a PX4 ULog or ArduPilot DataFlash log"));
  std::ofstream(dir / "notalog.ulg") << "t_us,x\n";
  EXPECT_THAT(scenario("{carrier: recorded, log: notalog.ulg}"), HasSubstr("not a PX4 ULog or an ArduPilot DataFlash log"));
  EXPECT_THAT(scenario("{carrier: recorded, log: " + test::sourcePath("tests/fuzz/corpus/fuzz_dataflash/sample.bin") + "}"),
              HasSubstr("no path: a DataFlash log needs XKF1 and ATT"));
  EXPECT_THAT(scenario("{carrier: recorded, log: x.ulg, nod_amplitude_deg: 1}"), HasSubstr("expected 0 with carrier: recorded"));
}

}  // namespace
}  // namespace tunnelsim::sim
