#include "sim/world/quadrotor.hpp"

#include <algorithm>
#include <cmath>

#include "sim/random.hpp"

namespace tunnelsim::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

/// A phase in [0, 2π) from 53 random bits.
double phaseOf(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53 * 2.0 * M_PI; }

/// SplitMix64: the next of a stream of independent 64-bit draws.
uint64_t nextBits(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A small rotation from its rotation vector.
Eigen::Matrix3d rotationOf(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

}  // namespace

Wander::Wander(double rms, double period_s, uint64_t bits) {
  // Three unit sinusoids have a variance of 3/2.
  amplitude_ = rms / std::sqrt(1.5);
  const double base = 2.0 * M_PI / period_s;
  const std::array<double, 3> ratio = {0.6, 1.0, 1.7};
  for (int k = 0; k < 3; ++k) {
    omega_[k] = base * ratio[k];
    phase_[k] = phaseOf(nextBits(bits));
  }
}

double Wander::value(double t) const {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += std::sin(omega_[k] * t + phase_[k]);
  return amplitude_ * sum;
}

double Wander::rate(double t) const {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += omega_[k] * std::cos(omega_[k] * t + phase_[k]);
  return amplitude_ * sum;
}

double Wander::acceleration(double t) const {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum -= omega_[k] * omega_[k] * std::sin(omega_[k] * t + phase_[k]);
  return amplitude_ * sum;
}

Quadrotor::Quadrotor(const TrajectoryOptions& options, const Eigen::Vector3d& p_start_world, uint64_t seed)
    : o_(options), p_start_(p_start_world), R_rest_(restRotation(options.facing)) {
  const double d = o_.distance_m, v = o_.speed_mps;
  if (o_.profile == SpeedProfile::Constant || d == 0) {
    v_peak_ = v;
    path_s_ = d / v;
  } else {
    // Raised-cosine ramps at a mean acceleration a: v_peak/a long, v_peak²/(2a) covered.
    const double a = o_.accel_mps2;
    v_peak_ = std::min(v, std::sqrt(a * d));
    ramp_s_ = v_peak_ / a;
    path_s_ = 2 * ramp_s_ + (d - v_peak_ * ramp_s_) / v_peak_;
  }
  const QuadrotorOptions& f = o_.flight;
  uint64_t state = streamSeed(seed, "flight");
  const std::array<double, 3> wander_rms = {f.drift_m, f.drift_m, f.height_wander_m};
  for (int i = 0; i < 3; ++i) wander_[i] = Wander(wander_rms[i], f.wander_period_s, nextBits(state));
  for (int i = 0; i < 2; ++i) gust_[i] = Wander(f.gust_mps2, f.gust_period_s, nextBits(state));
  for (double& p : oscillation_phase_) p = phaseOf(nextBits(state));
  for (double& p : vibration_phase_) p = phaseOf(nextBits(state));
}

Quadrotor::PathState Quadrotor::path(double t) const {
  const double tau = t - o_.flight.hover_s;
  if (tau <= 0) return {0, 0, 0};
  if (tau >= path_s_) return {o_.distance_m, 0, 0};
  const double V = v_peak_, T = ramp_s_;
  if (o_.profile == SpeedProfile::Constant) return {V * tau, V, 0};
  auto ramp = [&](double s) {  // the take-off ramp s into it
    const double w = 2.0 * M_PI / T;
    return PathState{V * (s * s / (2 * T) + (std::cos(w * s) - 1) / (w * w * T)),
                     V * (s / T - std::sin(w * s) / (w * T)), V / T * (1 - std::cos(w * s))};
  };
  if (tau < T) return ramp(tau);
  const double rest = path_s_ - tau;
  if (rest < T) {
    const PathState r = ramp(rest);
    return {o_.distance_m - r.x, r.v, -r.a};
  }
  return {V * T / 2 + V * (tau - T), V, 0};
}

Eigen::Vector3d Quadrotor::wander(double t) const {
  // Relative to the start, so that the camera starts at the standoff asked for.
  return {wander_[0].value(t) - wander_[0].value(0), wander_[1].value(t) - wander_[1].value(0),
          wander_[2].value(t) - wander_[2].value(0)};
}

Eigen::Vector3d Quadrotor::wanderAcceleration(double t) const {
  return {wander_[0].acceleration(t), wander_[1].acceleration(t), wander_[2].acceleration(t)};
}

double Quadrotor::alongTrack(double t) const { return path(t).x + wander(t).x(); }

double Quadrotor::speed(double t) const { return path(t).v + wander_[0].rate(t); }

Eigen::Matrix3d Quadrotor::tilt(double t) const {
  // Thrust per unit mass = a − g − draught (world z up): the body's z axis lies along it, its
  // x axis in the plane of z and the tunnel axis (no yaw).
  const double along = o_.flight.draught_mps2 + gust_[0].value(t);
  const Eigen::Vector3d draught(along, gust_[1].value(t), 0.0);
  const Eigen::Vector3d a = Eigen::Vector3d(path(t).a, 0, 0) + wanderAcceleration(t);
  const Eigen::Vector3d z = (a + Eigen::Vector3d(0, 0, kGravity_mps2) - draught).normalized();
  const Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitX()).normalized();
  Eigen::Matrix3d R;
  R << y.cross(z), y, z;
  return R;
}

Eigen::Matrix3d Quadrotor::bodyRotation(double t) const {
  const QuadrotorOptions& f = o_.flight;
  const double w_att = 2.0 * M_PI * f.attitude_oscillation_hz, w_mot = 2.0 * M_PI * f.motor_vibration_hz;
  const double a_att = f.attitude_oscillation_deg * kDeg, a_mot = f.motor_vibration_deg * kDeg;
  const Eigen::Vector3d oscillation(a_att * std::sin(w_att * t + oscillation_phase_[0]),
                                    a_att * std::sin(w_att * t + oscillation_phase_[1]), 0.0);
  // Each axis a few per cent apart in frequency, as rotors never turn at exactly one speed.
  Eigen::Vector3d vibration;
  for (int i = 0; i < 3; ++i) vibration[i] = a_mot * std::sin(w_mot * (1 + 0.03 * i) * t + vibration_phase_[i]);
  return tilt(t) * rotationOf(oscillation) * rotationOf(vibration);
}

Eigen::Isometry3d Quadrotor::T_world_camera(double t) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p_start_ + Eigen::Vector3d(path(t).x, 0, 0) + wander(t);
  T.linear() = bodyRotation(t) * R_rest_;
  return T;
}

Eigen::Vector3d Quadrotor::omega_camera(double t) const {
  constexpr double h = 1e-5;
  const Eigen::AngleAxisd turn(T_world_camera(t - h).linear().transpose() * T_world_camera(t + h).linear());
  return turn.axis() * (turn.angle() / (2 * h));
}

}  // namespace tunnelsim::sim
