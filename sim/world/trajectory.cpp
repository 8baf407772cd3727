#include "sim/world/trajectory.hpp"

#include "sim/world/recorded_trajectory.hpp"

#include "sim/world/quadrotor.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

double TrajectoryOptions::standoff() const {
  const FacingStandoffs& f = standoff_by_facing_m;
  const double by_facing = facing == Facing::Floor      ? f.floor
                           : facing == Facing::LeftWall  ? f.left_wall
                           : facing == Facing::RightWall ? f.right_wall
                                                         : f.ceiling;
  return by_facing > 0 ? by_facing : standoff_m;
}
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

std::unique_ptr<Trajectory> makeTrajectory(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world,
                                           uint64_t seed) {
  if (options.carrier == Carrier::Quadrotor) return std::make_unique<Quadrotor>(options, p_start_world, seed);
  if (options.carrier == Carrier::Recorded) {
    if (!options.recorded) throw std::invalid_argument("carrier recorded: the trajectory's log has not been read");
    return std::make_unique<RecordedTrajectory>(*options.recorded, options.facing, options.log_heading, p_start_world);
  }
  return std::make_unique<Walk>(options, p_start_world);
}

Walk::Walk(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world)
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

/// The speed profile without surge: constant, or trapezoid.
double Walk::baseSpeed(double t) const {
  if (t < 0 || t > duration_s_) return 0.0;
  if (o_.profile == SpeedProfile::Constant) return o_.speed_mps;
  const double a = o_.accel_mps2;
  if (t < t_accel_) return a * t;
  if (t <= duration_s_ - t_accel_) return v_peak_;
  return a * (duration_s_ - t);
}

double Walk::surgeIntegral(double t) const {
  const double w = twoPi(o_.surge_frequency_hz);
  if (o_.surge_fraction == 0.0 || w == 0.0) return 0.0;
  t = std::clamp(t, 0.0, duration_s_);
  // The base speed is linear on each piece: v = α + β·τ. ∫ (α+βτ) sin ωτ dτ =
  // −(α+βτ) cos ωτ / ω + β sin ωτ / ω².
  auto piece = [w](double alpha, double beta, double t0, double t1) {
    auto F = [&](double tau) { return -(alpha + beta * tau) * std::cos(w * tau) / w + beta * std::sin(w * tau) / (w * w); };
    return F(t1) - F(t0);
  };
  if (o_.profile == SpeedProfile::Constant) return piece(o_.speed_mps, 0.0, 0.0, t);
  const double a = o_.accel_mps2, t_brake = duration_s_ - t_accel_;
  double sum = piece(0.0, a, 0.0, std::min(t, t_accel_));
  if (t > t_accel_) sum += piece(v_peak_, 0.0, t_accel_, std::min(t, t_brake));
  if (t > t_brake) sum += piece(a * duration_s_, -a, t_brake, t);
  return sum;
}

double Walk::alongTrack(double t) const {
  t = std::clamp(t, 0.0, duration_s_);
  double base;
  if (o_.profile == SpeedProfile::Constant) {
    base = o_.speed_mps * t;
  } else {
    const double a = o_.accel_mps2, t_brake = duration_s_ - t_accel_;
    if (t < t_accel_) base = 0.5 * a * t * t;
    else if (t <= t_brake) base = 0.5 * a * t_accel_ * t_accel_ + v_peak_ * (t - t_accel_);
    else base = o_.distance_m - 0.5 * a * (duration_s_ - t) * (duration_s_ - t);
  }
  return base + o_.surge_fraction * surgeIntegral(t);
}

double Walk::speed(double t) const {
  return baseSpeed(t) * (1.0 + o_.surge_fraction * std::sin(twoPi(o_.surge_frequency_hz) * t));
}

Eigen::Isometry3d Walk::T_world_camera(double t) const {
  const double sway = o_.sway_amplitude_m * std::sin(twoPi(o_.sway_frequency_hz) * t);
  const double heave = o_.heave_amplitude_m * std::sin(twoPi(o_.heave_frequency_hz) * t);
  const double roll = o_.roll_amplitude_deg * M_PI / 180.0 * std::sin(twoPi(o_.roll_frequency_hz) * t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p_start_ + Eigen::Vector3d::UnitX() * alongTrack(t) + R_rest_.col(1) * sway +
                    R_rest_.col(2) * heave;
  const double nod = o_.nod_amplitude_deg * M_PI / 180.0 * std::sin(twoPi(o_.nod_frequency_hz) * t);
  T.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix() * R_rest_ *
               Eigen::AngleAxisd(nod, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

Eigen::Vector3d Walk::omega_camera(double t) const {
  const double deg = M_PI / 180.0;
  const double wr = twoPi(o_.roll_frequency_hz), wn = twoPi(o_.nod_frequency_hz);
  const double roll_rate = o_.roll_amplitude_deg * deg * wr * std::cos(wr * t);
  const double nod = o_.nod_amplitude_deg * deg * std::sin(wn * t);
  const double nod_rate = o_.nod_amplitude_deg * deg * wn * std::cos(wn * t);
  // R = Rx(roll)·R_rest·Ry(nod): body rate = roll'·Ry(nod)ᵀ·x + nod'·y (R_rest keeps x as x).
  return roll_rate * Eigen::Vector3d(std::cos(nod), 0.0, std::sin(nod)) + nod_rate * Eigen::Vector3d::UnitY();
}

Eigen::Vector3d Trajectory::acceleration_world(double t) const {
  constexpr double h = 5e-4;
  // Inside the run, so the start and stop of a constant-speed walk are not read as a kick.
  t = std::clamp(t, h, std::max(h, duration_s() - h));
  const Eigen::Vector3d p0 = T_world_camera(t - h).translation(), p1 = T_world_camera(t).translation(),
                        p2 = T_world_camera(t + h).translation();
  return (p2 - 2.0 * p1 + p0) / (h * h);
}

Eigen::Vector3d Trajectory::specificForce_camera(double t) const {
  const Eigen::Vector3d gravity_world(0.0, 0.0, -kGravity_mps2);  // world z is up
  return T_world_camera(t).linear().transpose() * (acceleration_world(t) - gravity_world);
}

}  // namespace tunnelsim::sim
