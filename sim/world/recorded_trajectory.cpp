#include "sim/world/recorded_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tunnelsim::sim {

namespace {

/// The sample interval holding t: the index k with t_k <= t < t_{k+1}, clamped to the ends.
size_t segment(const std::vector<double>& t_s, double t) {
  const size_t hi = size_t(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  return std::clamp<size_t>(hi, 1, t_s.size() - 1) - 1;
}

constexpr double kStep_s = 0.5e-3;  // central differences over ±0.5 ms, as the other carriers

/// World (x along the tunnel, z up) <-> north-east-down: its own inverse.
const Eigen::Matrix3d kNedWorld = Eigen::Vector3d(1, -1, -1).asDiagonal();

/// At rest and level, heading along the tunnel, the body frame is the floor-facing camera's.
Eigen::Matrix3d bodyToCamera(Facing facing) {
  return Trajectory::restRotation(Facing::Floor).transpose() * Trajectory::restRotation(facing);
}

}  // namespace

std::pair<estimator::TimedPosition, estimator::TimedAttitude> asLogged(int64_t t_us, const Eigen::Isometry3d& T_world_camera,
                                                                       Facing facing) {
  const Eigen::Vector3d p = kNedWorld * T_world_camera.translation();
  const Eigen::Quaterniond q(kNedWorld * T_world_camera.linear() * bodyToCamera(facing).transpose());
  return {{t_us, p.x(), p.y(), p.z()}, {t_us, {q.w(), q.x(), q.y(), q.z()}}};
}

RecordedTrajectory::RecordedTrajectory(const estimator::FlownPath& path, Facing facing, LogHeading log_heading,
                                       const Eigen::Vector3d& p_start_world)
    : p_start_(p_start_world) {
  const auto& P = path.positions;
  const auto& A = path.attitudes;
  t0_us_ = std::max(P.front().t_us, A.front().t_us);
  const int64_t end_us = std::min(P.back().t_us, A.back().t_us);
  if (P.size() < 2 || A.size() < 2 || end_us <= t0_us_) {
    throw std::invalid_argument("the log's positions and attitudes share no stretch of time");
  }
  duration_s_ = (end_us - t0_us_) * 1e-6;
  for (const auto& s : P) pt_s_.push_back((s.t_us - t0_us_) * 1e-6), p_.emplace_back(s.x, s.y, s.z);
  for (const auto& s : A) at_s_.push_back((s.t_us - t0_us_) * 1e-6), q_.push_back(Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).normalized());
  // Catmull-Rom tangents for unevenly spaced samples; one-sided at the ends.
  const size_t n = p_.size();
  for (size_t k = 0; k < n; ++k) {
    const size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    tangent_.push_back((p_[b] - p_[a]) / (pt_s_[b] - pt_s_[a]));
  }
  p0_local_ = positionLocal(0);
  // Turn the path about the vertical so that its net horizontal travel runs along +x (or not).
  const Eigen::Vector3d travel = positionLocal(duration_s_) - p0_local_;
  const bool turned = log_heading == LogHeading::Travel && std::hypot(travel.x(), travel.y()) > 1e-3;
  const double heading = turned ? std::atan2(travel.y(), travel.x()) : 0.0;
  R_world_local_ = kNedWorld * Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  R_body_camera_ = bodyToCamera(facing);
}

Eigen::Vector3d RecordedTrajectory::positionLocal(double t) const {
  t = std::clamp(t, pt_s_.front(), pt_s_.back());
  const size_t k = segment(pt_s_, t);
  const double h = pt_s_[k + 1] - pt_s_[k], s = (t - pt_s_[k]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * p_[k] + h10 * h * tangent_[k] + h01 * p_[k + 1] + h11 * h * tangent_[k + 1];
}

Eigen::Quaterniond RecordedTrajectory::attitude(double t) const {
  t = std::clamp(t, at_s_.front(), at_s_.back());
  const size_t k = segment(at_s_, t);
  return q_[k].slerp((t - at_s_[k]) / (at_s_[k + 1] - at_s_[k]), q_[k + 1]);
}

double RecordedTrajectory::alongTrack(double t) const { return (R_world_local_ * (positionLocal(t) - p0_local_)).x(); }

double RecordedTrajectory::speed(double t) const {
  return (alongTrack(t + kStep_s) - alongTrack(t - kStep_s)) / (2 * kStep_s);
}

Eigen::Isometry3d RecordedTrajectory::T_world_camera(double t) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_world_local_ * attitude(t).toRotationMatrix() * R_body_camera_;
  T.translation() = p_start_ + R_world_local_ * (positionLocal(t) - p0_local_);
  return T;
}

Eigen::Vector3d RecordedTrajectory::omega_camera(double t) const {
  const Eigen::Matrix3d before = T_world_camera(t - kStep_s).linear(), after = T_world_camera(t + kStep_s).linear();
  const Eigen::AngleAxisd turn(before.transpose() * after);  // in the camera frame
  return turn.axis() * turn.angle() / (2 * kStep_s);
}

}  // namespace tunnelsim::sim
