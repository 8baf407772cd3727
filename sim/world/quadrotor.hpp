#pragma once
// A quadrotor flying the module down the tunnel: the path's speed profile, the position loop's
// slow wander, an attitude that follows from the airframe's dynamics (its thrust tilts to
// accelerate and to hold against the draught), the attitude loop's limit cycle and the rotors'
// vibration. A const function of time, like every Trajectory.

#include <array>

#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

/// A smooth random wander: three sinusoids of random phase at 0.6, 1 and 1.7 times a base
/// frequency, scaled so that their sum has the RMS asked for. Value and two derivatives in
/// closed form, so the airframe's tilt follows exactly from its acceleration.
class Wander {
 public:
  Wander() = default;
  Wander(double rms, double period_s, uint64_t bits);
  double value(double t) const;
  double rate(double t) const;
  double acceleration(double t) const;

 private:
  double amplitude_ = 0;
  std::array<double, 3> omega_{}, phase_{};
};

class Quadrotor final : public Trajectory {
 public:
  /// `p_start_world`: camera centre at t = 0 (hovering at the standoff); `seed` draws the
  /// wander's, gusts' and oscillations' phases.
  Quadrotor(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world, uint64_t seed);

  double duration_s() const override { return 2 * o_.flight.hover_s + path_s_; }
  double alongTrack(double t) const override;
  double speed(double t) const override;
  Eigen::Isometry3d T_world_camera(double t) const override;
  /// The body rate of T_world_camera by a central difference over ±10 µs (relative error
  /// ~(ω·h)²/6: 10⁻⁸ for 150 Hz vibration).
  Eigen::Vector3d omega_camera(double t) const override;

  /// The airframe's attitude without the attitude loop's oscillation or the vibration: its
  /// thrust along the specific force the path and the draught ask for (world <- body).
  Eigen::Matrix3d tilt(double t) const;

 private:
  struct PathState {
    double x, v, a;  ///< along the tunnel, before the wander
  };
  PathState path(double t) const;
  Eigen::Vector3d wander(double t) const;
  Eigen::Vector3d wanderAcceleration(double t) const;
  Eigen::Matrix3d bodyRotation(double t) const;

  TrajectoryOptions o_;
  Eigen::Vector3d p_start_;
  Eigen::Matrix3d R_rest_;
  double path_s_ = 0, ramp_s_ = 0, v_peak_ = 0;
  std::array<Wander, 3> wander_;    ///< along, across, height
  std::array<Wander, 2> gust_;      ///< along, across
  std::array<double, 2> oscillation_phase_{};
  std::array<double, 3> vibration_phase_{};
};

}  // namespace tunnelsim::sim
