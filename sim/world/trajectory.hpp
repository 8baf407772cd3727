#pragma once
// Ground truth: the module's motion as a const function of time.

#include <Eigen/Geometry>

namespace tunnelsim::sim {

inline constexpr double kGravity_mps2 = 9.80665;  ///< standard gravity

/// The surface the module's camera (and lidar, LED) point at.
enum class Facing { Floor, LeftWall, RightWall, Ceiling };

enum class SpeedProfile {
  Constant,   ///< the whole distance at speed_mps
  Trapezoid,  ///< accelerate at accel_mps2, cruise at speed_mps, brake to a stop
};

/// Per-surface distances for a carrier that holds the module differently for each surface
/// (0: use standoff_m).
struct FacingStandoffs {
  double floor = 0, left_wall = 0, right_wall = 0, ceiling = 0;
};

struct TrajectoryOptions {
  Facing facing = Facing::Floor;             ///< surface looked at
  double standoff_m = 1.0;                   ///< camera to that surface, along the optical axis
  FacingStandoffs standoff_by_facing_m;      ///< overrides standoff_m for the surfaces it names
  double start_x_m = 2.0;                    ///< start position along the tunnel
  double distance_m = 50.0;                  ///< travelled along the tunnel axis
  double speed_mps = 0.5;                    ///< constant or cruise speed
  SpeedProfile profile = SpeedProfile::Constant;  ///< speed over time
  double accel_mps2 = 0.25;                  ///< acceleration and braking (trapezoid)
  double sway_amplitude_m = 0.0;             ///< sideways oscillation, parallel to the surface
  double sway_frequency_hz = 0.3;
  double heave_amplitude_m = 0.0;            ///< oscillation towards/away from the surface
  double heave_frequency_hz = 0.2;
  double roll_amplitude_deg = 0.0;           ///< rotation about the tunnel axis
  double roll_frequency_hz = 0.5;
  double nod_amplitude_deg = 0.0;            ///< rotation about camera y: tilts the view along the tunnel
  double nod_frequency_hz = 1.8;
  double surge_fraction = 0.0;               ///< speed modulation: v(t)·(1 + surge·sin 2πft), a carrier's gait
  double surge_frequency_hz = 1.8;

  /// Camera to the faced surface: standoff_by_facing_m's entry for it, else standoff_m.
  double standoff() const;
};

/// Camera frame: x along the tunnel (+x world), z towards the faced surface, y = z × x.
class Trajectory {
 public:
  /// `p_start_world`: camera centre at t = 0; the facing direction comes from the options.
  Trajectory(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world);

  double duration_s() const { return duration_s_; }
  /// Distance travelled along the tunnel axis at time t (s); the quantity estimators measure.
  double alongTrack(double t) const;
  double speed(double t) const;
  Eigen::Isometry3d T_world_camera(double t) const;
  /// Angular velocity of the camera in the camera frame (rad/s): what a gyro on it measures.
  Eigen::Vector3d omega_camera(double t) const;
  /// Acceleration of the camera centre in the world frame (m/s²), by a central difference of
  /// the pose over ±0.5 ms: exact for the quadratic pieces, 10⁻⁴ relative for a 2 Hz gait.
  Eigen::Vector3d acceleration_world(double t) const;
  /// What an accelerometer fixed to the camera measures: the specific force a − g in the
  /// camera frame (m/s²); at rest it reads +9.81 m/s² upwards.
  Eigen::Vector3d specificForce_camera(double t) const;

  /// Unit vector from the camera towards the faced surface at rest (world frame).
  static Eigen::Vector3d facingDirection(Facing facing);
  /// Rotation world <- camera at rest for a facing.
  static Eigen::Matrix3d restRotation(Facing facing);

 private:
  double baseSpeed(double t) const;
  /// ∫₀ᵗ baseSpeed(τ)·sin(ωτ) dτ, the distance the surge adds, in closed form.
  double surgeIntegral(double t) const;

  TrajectoryOptions o_;
  Eigen::Vector3d p_start_;
  Eigen::Matrix3d R_rest_;
  double duration_s_ = 0, t_accel_ = 0, v_peak_ = 0;
};

}  // namespace tunnelsim::sim
