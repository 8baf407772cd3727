#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {
namespace {

TEST(Trajectory, RestFramesAreRightHandedWithXAlongTheTunnel) {
  for (Facing f : {Facing::Floor, Facing::Ceiling, Facing::LeftWall, Facing::RightWall}) {
    const Eigen::Matrix3d R = Trajectory::restRotation(f);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitX()));
    EXPECT_TRUE(R.col(2).isApprox(Trajectory::facingDirection(f)));
  }
}

TEST(Trajectory, ConstantSpeedCoversTheDistance) {
  TrajectoryOptions o;
  o.distance_m = 10;
  o.speed_mps = 0.5;
  const Walk t(o, {2, 0, 1});
  EXPECT_DOUBLE_EQ(t.duration_s(), 20.0);
  EXPECT_DOUBLE_EQ(t.alongTrack(7.0), 3.5);
  EXPECT_DOUBLE_EQ(t.alongTrack(99.0), 10.0);
  EXPECT_TRUE(t.T_world_camera(4.0).translation().isApprox(Eigen::Vector3d(4, 0, 1)));
}

TEST(Trajectory, TrapezoidAcceleratesCruisesAndStops) {
  TrajectoryOptions o;
  o.profile = SpeedProfile::Trapezoid;
  o.distance_m = 10;
  o.speed_mps = 1.0;
  o.accel_mps2 = 0.5;  // 2 s and 1 m to reach cruise, same to stop
  const Walk t(o, {0, 0, 1});
  EXPECT_DOUBLE_EQ(t.duration_s(), 2 + 8 + 2);
  EXPECT_DOUBLE_EQ(t.alongTrack(2.0), 1.0);
  EXPECT_DOUBLE_EQ(t.alongTrack(12.0), 10.0);
  EXPECT_DOUBLE_EQ(t.speed(5.0), 1.0);
  EXPECT_DOUBLE_EQ(t.speed(11.0), 0.5);
}

TEST(Trajectory, TooShortForCruiseBecomesTriangular) {
  TrajectoryOptions o;
  o.profile = SpeedProfile::Trapezoid;
  o.distance_m = 1;
  o.speed_mps = 2.0;
  o.accel_mps2 = 1.0;
  const Walk t(o, {0, 0, 1});
  EXPECT_DOUBLE_EQ(t.duration_s(), 2.0);
  EXPECT_DOUBLE_EQ(t.speed(1.0), 1.0);
  EXPECT_DOUBLE_EQ(t.alongTrack(2.0), 1.0);
}

/// Numeric derivative of alongTrack against speed(): the closed forms must agree.
TEST(Trajectory, SpeedIsTheDerivativeOfDistanceWithSurge) {
  for (SpeedProfile p : {SpeedProfile::Constant, SpeedProfile::Trapezoid}) {
    TrajectoryOptions o;
    o.profile = p;
    o.distance_m = 6;
    o.speed_mps = 0.6;
    o.accel_mps2 = 0.3;
    o.surge_fraction = 0.2;
    o.surge_frequency_hz = 1.3;
    const Walk t(o, {0, 0, 1});
    for (double s = 0.05; s < t.duration_s(); s += 0.37) {
      const double h = 1e-5;
      const double numeric = (t.alongTrack(s + h) - t.alongTrack(s - h)) / (2 * h);
      EXPECT_NEAR(numeric, t.speed(s), 1e-6) << "t = " << s;
    }
  }
}

/// Numeric derivative of the rotation against omega_camera().
TEST(Trajectory, GyroTruthIsTheBodyRateOfThePose) {
  TrajectoryOptions o;
  o.facing = Facing::LeftWall;
  o.roll_amplitude_deg = 3;
  o.roll_frequency_hz = 0.7;
  o.nod_amplitude_deg = 2;
  o.nod_frequency_hz = 1.9;
  const Walk t(o, {0, 1, 1.5});
  for (double s : {0.1, 0.77, 1.3, 2.9}) {
    const double h = 1e-6;
    const Eigen::Matrix3d R0 = t.T_world_camera(s - h).linear(), R1 = t.T_world_camera(s + h).linear();
    const Eigen::Matrix3d Rdot = (R1 - R0) / (2 * h);
    const Eigen::Matrix3d W = t.T_world_camera(s).linear().transpose() * Rdot;  // skew(ω_body)
    const Eigen::Vector3d numeric(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_TRUE(numeric.isApprox(t.omega_camera(s), 1e-6)) << numeric.transpose() << " vs "
                                                           << t.omega_camera(s).transpose();
  }
}

}  // namespace
}  // namespace tunnelsim::sim
