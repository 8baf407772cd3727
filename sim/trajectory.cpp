#include "sim/trajectory.hpp"

#include <cmath>

namespace tunnelsim::sim {
namespace {
double twoPi(double f) { return 2.0 * M_PI * f; }
}  // namespace

Eigen::Vector3d Trajectory::facingDirection(Facing facing) {
  switch (facing) {
    case Facing::Floor: return -Eigen::Vector3d::UnitZ();
    case Facing::Ceiling: return Eigen::Vector3d::UnitZ();
    case Facing::LeftWall: return Eigen::Vector3d::UnitY();
    case Facing::RightWall: return -Eigen::Vector3d::UnitY();
  }
  return -Eigen::Vector3d::UnitZ();
}

Eigen::Matrix3d Trajectory::restRotation(Facing facing) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z = facingDirection(facing);
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return R;
}

Trajectory::Trajectory(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world)
    : o_(options), p_start_(p_start_world), R_rest_(restRotation(options.facing)) {
  const double d = o_.distance_m, v = o_.speed_mps;
  if (o_.profile == SpeedProfile::Constant) {
    v_peak_ = v;
    duration_s_ = d / v;
    return;
  }
  const double a = o_.accel_mps2;
  const double d_accel = v * v / (2 * a);
  if (2 * d_accel >= d) {  // too short to reach cruise speed: accelerate then brake
    v_peak_ = std::sqrt(a * d);
    t_accel_ = v_peak_ / a;
    duration_s_ = 2 * t_accel_;
  } else {
    v_peak_ = v;
    t_accel_ = v / a;
    duration_s_ = 2 * t_accel_ + (d - 2 * d_accel) / v;
  }
}

double Trajectory::alongTrack(double t) const {
  if (t <= 0) return 0.0;
  if (t >= duration_s_) return o_.distance_m;
  if (o_.profile == SpeedProfile::Constant) return o_.speed_mps * t;
  const double a = o_.accel_mps2;
  if (t < t_accel_) return 0.5 * a * t * t;
  const double t_brake = duration_s_ - t_accel_;
  if (t <= t_brake) return 0.5 * a * t_accel_ * t_accel_ + v_peak_ * (t - t_accel_);
  const double left = duration_s_ - t;
  return o_.distance_m - 0.5 * a * left * left;
}

double Trajectory::speed(double t) const {
  if (t < 0 || t > duration_s_) return 0.0;
  if (o_.profile == SpeedProfile::Constant) return o_.speed_mps;
  const double a = o_.accel_mps2;
  if (t < t_accel_) return a * t;
  if (t <= duration_s_ - t_accel_) return v_peak_;
  return a * (duration_s_ - t);
}

Eigen::Isometry3d Trajectory::T_world_camera(double t) const {
  const double sway = o_.sway_amplitude_m * std::sin(twoPi(o_.sway_frequency_hz) * t);
  const double heave = o_.heave_amplitude_m * std::sin(twoPi(o_.heave_frequency_hz) * t);
  const double roll = o_.roll_amplitude_deg * M_PI / 180.0 * std::sin(twoPi(o_.roll_frequency_hz) * t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p_start_ + Eigen::Vector3d::UnitX() * alongTrack(t) + R_rest_.col(1) * sway +
                    R_rest_.col(2) * heave;
  T.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix() * R_rest_;
  return T;
}

Eigen::Vector3d Trajectory::omega_camera(double t) const {
  const double w = twoPi(o_.roll_frequency_hz);
  const double roll_rate = o_.roll_amplitude_deg * M_PI / 180.0 * w * std::cos(w * t);
  // Roll is about world x, which is camera x at every roll angle.
  return Eigen::Vector3d(roll_rate, 0.0, 0.0);
}

}  // namespace tunnelsim::sim
