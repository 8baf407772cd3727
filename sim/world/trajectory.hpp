#pragma once
// Ground truth: the module's motion as a const function of time, carried by a walker
// (Walk) or flown by a quadrotor (Quadrotor, quadrotor.hpp).

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

namespace tunnelsim::estimator {
struct FlownPath;
}

namespace tunnelsim::sim {

inline constexpr double kGravity_mps2 = 9.80665;  ///< standard gravity

/// The surface the module's camera (and lidar, LED) point at.
enum class Facing { Floor, LeftWall, RightWall, Ceiling };

enum class SpeedProfile {
  Constant,   ///< the whole distance at speed_mps
  Trapezoid,  ///< accelerate at accel_mps2, cruise at speed_mps, brake to a stop
};

/// How a recorded path is turned into the tunnel.
enum class LogHeading {
  Travel,  ///< its net horizontal travel, first sample to last, runs along the tunnel
  North,   ///< as logged: the log's north runs along the tunnel
};

/// What moves the module.
enum class Carrier {
  Walker,     ///< hand-carried down the tunnel: a gait's surge, heave, nod and roll
  Quadrotor,  ///< flown: attitude from the airframe's dynamics (flight.hpp)
  Recorded,   ///< the path a real vehicle flew, from its log (recorded_trajectory.hpp)
};

/// A quadrotor's flight along the path (trajectory.flight; carrier: quadrotor). The path's
/// speed and profile are the trajectory's: `trapezoid` takes off into forward flight and stops
/// with smooth (raised-cosine) acceleration, `constant` is in cruise from the start.
struct QuadrotorOptions {
  double hover_s = 1.0;                   ///< hovering before the path starts and after it ends
  double drift_m = 0.05;                  ///< position loop: RMS wander along and across the tunnel
  double height_wander_m = 0.03;          ///< position loop: RMS wander in height
  double wander_period_s = 6.0;           ///< the wanders' typical period
  double attitude_oscillation_deg = 0.5;  ///< attitude loop's limit cycle: amplitude about roll and pitch
  double attitude_oscillation_hz = 4.0;
  double motor_vibration_deg = 0.02;      ///< the rotors' vibration of the airframe, about every axis
  double motor_vibration_hz = 150.0;
  double draught_mps2 = 0.0;              ///< ventilation: mean push along the tunnel (drag per unit mass)
  double gust_mps2 = 0.0;                 ///< its slow variation, RMS, along and across the tunnel
  double gust_period_s = 10.0;            ///< the gusts' typical period
};

/// Per-surface distances for a carrier that holds the module differently for each surface
/// (0: use standoff_m).
struct FacingStandoffs {
  double floor = 0, left_wall = 0, right_wall = 0, ceiling = 0;
};

struct TrajectoryOptions {
  Carrier carrier = Carrier::Walker;         ///< walked or flown
  QuadrotorOptions flight;                      ///< the quadrotor's (carrier: quadrotor)
  std::string log;                           ///< carrier recorded: the PX4 ULog or DataFlash log whose path is flown
  LogHeading log_heading = LogHeading::Travel;  ///< carrier recorded: what in the log runs along the tunnel
  std::shared_ptr<const estimator::FlownPath> recorded;  ///< that path, read when the scenario is loaded
  Facing facing = Facing::Floor;             ///< surface looked at
  double standoff_m = 1.0;                   ///< camera to that surface, along the optical axis
  FacingStandoffs standoff_by_facing_m;      ///< overrides standoff_m for the surfaces it names
  double start_x_m = 2.0;                    ///< start position along the tunnel
  double lateral_offset_m = 0.0;             ///< the path's offset across the tunnel (world y) from its axis
  double distance_m = 50.0;                  ///< travelled along the tunnel axis
  double speed_mps = 0.5;                    ///< constant or cruise speed
  SpeedProfile profile = SpeedProfile::Constant;  ///< speed over time
  double accel_mps2 = 0.25;                  ///< acceleration and braking (trapezoid)
  // The walker's gait (carrier: walker):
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
/// World frame: x along the tunnel, z up.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  virtual double duration_s() const = 0;
  /// Distance travelled along the tunnel axis at time t (s); the quantity estimators measure.
  virtual double alongTrack(double t) const = 0;
  virtual double speed(double t) const = 0;
  virtual Eigen::Isometry3d T_world_camera(double t) const = 0;
  /// Angular velocity of the camera in the camera frame (rad/s): what a gyro on it measures.
  virtual Eigen::Vector3d omega_camera(double t) const = 0;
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
};

/// The carrier the options name, starting with the camera centre at `p_start_world`; `seed`
/// draws the flight's wander and gusts (a walk has none).
std::unique_ptr<Trajectory> makeTrajectory(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world,
                                           uint64_t seed);

/// What a sensor fixed to the carrier sees of its trajectory: its camera at `T_camera_sensor` in
/// the carrier's camera frame (the carrier is rigid; the lever arm's own acceleration is kept).
class MountedTrajectory final : public Trajectory {
 public:
  MountedTrajectory(const Trajectory& carrier, const Eigen::Isometry3d& T_camera_sensor)
      : carrier_(carrier), T_camera_sensor_(T_camera_sensor) {}
  double duration_s() const override { return carrier_.duration_s(); }
  double alongTrack(double t) const override { return carrier_.alongTrack(t); }
  double speed(double t) const override { return carrier_.speed(t); }
  Eigen::Isometry3d T_world_camera(double t) const override { return carrier_.T_world_camera(t) * T_camera_sensor_; }
  Eigen::Vector3d omega_camera(double t) const override {
    return T_camera_sensor_.linear().transpose() * carrier_.omega_camera(t);
  }

 private:
  const Trajectory& carrier_;
  Eigen::Isometry3d T_camera_sensor_;
};

/// Carried by a walker: the speed profile, modulated by the gait's surge, plus sway, heave,
/// roll and nod as sinusoids.
class Walk final : public Trajectory {
 public:
  /// `p_start_world`: camera centre at t = 0; the facing direction comes from the options.
  Walk(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world);

  double duration_s() const override { return duration_s_; }
  double alongTrack(double t) const override;
  double speed(double t) const override;
  Eigen::Isometry3d T_world_camera(double t) const override;
  Eigen::Vector3d omega_camera(double t) const override;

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
