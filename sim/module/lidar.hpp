#pragma once
// Garmin Lidar Lite v3 on the module: range to the surface along its own axis, noise, 1 cm
// resolution, and the systematic error that the module's calibration r = 1.07·raw − 100 undoes.

#include <cstdint>
#include <limits>
#include <random>

#include "sim/module/faults.hpp"

namespace tunnelsim::sim {

struct LidarOptions {
  double rate_hz = 50.0;                ///< measurements per second
  double noise_m = 0.01;                ///< σ of the range noise (datasheet: ±2.5 cm)
  double min_range_m = 0.05;            ///< closer than this: no return (0)
  double max_range_m = 40.0;            ///< farther than this: no return (0)
  double calibration_scale = 1.07;      ///< true_cm = scale·raw_cm + offset_cm
  double calibration_offset_cm = -100;  ///< (the module's calibration, inverted here)
};

/// What the pulse meets: how far, at what incidence, and how the surface sends 905 nm light
/// back (a diffuse part and a specular one of GGX facets: water, glossy liner).
struct LidarTarget {
  double range_m = std::numeric_limits<double>::infinity();
  double cos_incidence = 1.0;
  double diffuse_reflectance = 0.7;  ///< the datasheet's reference target
  double specular_f0 = 0.0;          ///< Fresnel reflectance at normal incidence
  double roughness = 0.3;            ///< GGX α: the facets' (ripples') slopes
  /// Through a transparent surface (water), a second echo from what lies under it.
  struct Beneath {
    double transmission = 0.0;        ///< of the pulse there and back (0: nothing beneath)
    double apparent_range_m = 0.0;    ///< where it appears to be: the spreading loss's range
    double time_range_m = 0.0;        ///< what its time of flight says (slower in water)
    double cos_incidence = 1.0;
    double diffuse_reflectance = 0.0;
  } beneath{};
};

class LidarLite {
 public:
  /// `seed` drives the range noise, `fault_seed` the faults and `glint_seed` a specular
  /// return's fluctuation (each its own stream).
  LidarLite(LidarOptions options, uint64_t seed, LidarFaults faults = {}, uint64_t fault_seed = 0,
            uint64_t glint_seed = 0);
  /// The raw reading (integer cm) at time t; 0 when there is no return. Calls come in time
  /// order. A bare range is the datasheet's 70 % diffuse target, square on.
  int measure(double t_s, const LidarTarget& target);
  int measure(double t_s, double true_range_m) { return measure(t_s, LidarTarget{true_range_m}); }
  /// The pulse's mean return against the weakest it detects (the datasheet's 70 % diffuse
  /// target at its 40 m): diffuse ρ·cosθ/π and specular F·D(θ)·G/(4·cosθ), over r².
  static double meanSignal(const LidarTarget& target, double max_range_m);
  /// What is left of a pulse that enters a transparent surface at `cos_incidence`, crosses
  /// `path_m` of it to what lies beneath, and comes back: the surface's Fresnel transmission
  /// (Schlick's, index n) both ways and the loss inside, exp(−2·attenuation·path).
  static double twoWayTransmission(double cos_incidence, double n, double path_m, double attenuation_per_m);
  /// The echo from beneath a transparent surface, against the same weakest return.
  static double beneathSignal(const LidarTarget& target, double max_range_m);
  /// The share of pulses that find no return: 1 − exp(−(1 − s_d)/s_s) when the steady parts
  /// s_d (diffuse, and the echo from beneath) are under the threshold, the glints' s_s
  /// fluctuating exponentially.
  static double noReturnProbability(const LidarTarget& target, double max_range_m);
  const LidarOptions& options() const { return o_; }
  /// The last pulse's echo: how far it said the surface was, before noise and faults (0: none).
  double lastEchoRange() const { return last_echo_m_; }

 private:
  int healthy(double true_range_m);
  /// The range this pulse's echo says (infinite: too weak to detect). Its specular part, a few
  /// glints of the ripples in the beam, fluctuates from pulse to pulse as an exponential
  /// variable; an echo from beneath the water overlaps the surface's (decimetres apart, under
  /// the receiver's pulse length), so the two merge at their signal-weighted range.
  double echo(const LidarTarget& target);
  LidarOptions o_;
  LidarFaults faults_;
  std::mt19937_64 rng_, fault_rng_, glint_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  BurstProcess dropouts_;
  int last_raw_cm_ = 0;
  double last_echo_m_ = 0;
};

}  // namespace tunnelsim::sim
