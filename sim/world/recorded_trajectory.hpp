#pragma once
// A path a real vehicle flew, from its autopilot's log (estimator::readFlownPathFile), flown
// again in any scene: its positions relative to the first, from the trajectory's start, turned
// about the vertical so that its net horizontal travel runs along the tunnel (+x), or with the
// log's north along it; its attitudes turned the same way, the module fixed to the body as a
// downward camera is to the body frame (forward, right, down), turned to the facing.

#include <utility>
#include <vector>

#include "estimator/flown_path.hpp"
#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

/// A camera pose in the world as the log of a vehicle carrying the module would hold it: the
/// position north-east-down (x, −y, −z), the attitude the body's (forward, right, down), the
/// module turned to `facing`. RecordedTrajectory undoes it (and turns the heading).
std::pair<estimator::TimedPosition, estimator::TimedAttitude> asLogged(int64_t t_us, const Eigen::Isometry3d& T_world_camera,
                                                                       Facing facing);

class RecordedTrajectory final : public Trajectory {
 public:
  /// Throws std::invalid_argument when the positions and the attitudes share no time.
  RecordedTrajectory(const estimator::FlownPath& path, Facing facing, LogHeading heading, const Eigen::Vector3d& p_start_world);

  double duration_s() const override { return duration_s_; }
  double alongTrack(double t) const override;
  double speed(double t) const override;
  Eigen::Isometry3d T_world_camera(double t) const override;
  Eigen::Vector3d omega_camera(double t) const override;

  /// The log's time (µs) of the trajectory's t = 0.
  int64_t start_us() const { return t0_us_; }

 private:
  Eigen::Vector3d positionLocal(double t) const;  ///< the log's local frame, cubic Hermite
  Eigen::Quaterniond attitude(double t) const;    ///< body -> local, slerp

  std::vector<double> pt_s_, at_s_;                ///< sample times from t0 (s)
  std::vector<Eigen::Vector3d> p_, tangent_;
  std::vector<Eigen::Quaterniond> q_;
  int64_t t0_us_ = 0;
  double duration_s_ = 0;
  Eigen::Vector3d p0_local_, p_start_;
  Eigen::Matrix3d R_world_local_;                  ///< north-east-down -> world, the heading aligned
  Eigen::Matrix3d R_body_camera_;
};

}  // namespace tunnelsim::sim
