#include "sim/module/lidar.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

LidarLite::LidarLite(LidarOptions options, uint64_t seed, LidarFaults faults, uint64_t fault_seed,
                     uint64_t glint_seed)
    : o_(options),
      faults_(faults),
      rng_(seed),
      fault_rng_(fault_seed),
      glint_rng_(glint_seed),
      dropouts_(faults.dropout_rate_hz, faults.dropout_s, fault_seed ^ 0x9E3779B97F4A7C15ull) {}

int LidarLite::healthy(double true_range_m) {
  const double noisy_m = true_range_m + o_.noise_m * normal_(rng_);
  if (!std::isfinite(true_range_m) || true_range_m < o_.min_range_m || true_range_m > o_.max_range_m) {
    return 0;
  }
  const double raw_cm = (noisy_m * 100.0 - o_.calibration_offset_cm) / o_.calibration_scale;
  return static_cast<int>(std::max(0L, std::lround(raw_cm)));
}

double LidarLite::meanSignal(const LidarTarget& target, double max_range_m) {
  const double c = std::clamp(target.cos_incidence, 1e-3, 1.0), r = target.range_m;
  const double a2 = target.roughness * target.roughness;
  const double q = c * c * (a2 - 1.0) + 1.0;
  const double facets = a2 / (M_PI * q * q);  // GGX: the share of facets facing the lidar
  const double k = 0.5 * target.roughness, g1 = c / (c * (1.0 - k) + k);
  const double specular = target.specular_f0 * facets * g1 * g1 / (4.0 * c);
  const double diffuse = target.diffuse_reflectance * c / M_PI;
  const double weakest = 0.7 / M_PI / (max_range_m * max_range_m);
  return (diffuse + specular) / (r * r) / weakest;
}

namespace {
/// The target's diffuse and specular parts on their own.
std::pair<LidarTarget, LidarTarget> parts(const LidarTarget& t) {
  LidarTarget diffuse = t, specular = t;
  diffuse.specular_f0 = 0;
  specular.diffuse_reflectance = 0;
  return {diffuse, specular};
}
}  // namespace

double LidarLite::twoWayTransmission(double cos_incidence, double n, double path_m, double attenuation_per_m) {
  const double f0 = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
  const double m = 1.0 - std::clamp(cos_incidence, 0.0, 1.0);
  const double t = 1.0 - (f0 + (1.0 - f0) * m * m * m * m * m);
  return t * t * std::exp(-2.0 * attenuation_per_m * path_m);
}

double LidarLite::beneathSignal(const LidarTarget& t, double max_range_m) {
  const LidarTarget::Beneath& b = t.beneath;
  if (b.transmission <= 0) return 0.0;
  LidarTarget under;
  under.range_m = b.apparent_range_m;
  under.cos_incidence = b.cos_incidence;
  under.diffuse_reflectance = b.diffuse_reflectance * b.transmission;
  return meanSignal(under, max_range_m);
}

double LidarLite::noReturnProbability(const LidarTarget& t, double max_range_m) {
  const auto [diffuse, specular] = parts(t);
  const double s_d = meanSignal(diffuse, max_range_m) + beneathSignal(t, max_range_m);
  const double s_s = meanSignal(specular, max_range_m);
  if (s_d >= 1.0) return 0.0;
  return s_s > 0 ? 1.0 - std::exp(-(1.0 - s_d) / s_s) : 1.0;
}

double LidarLite::echo(const LidarTarget& t) {
  const auto [diffuse, specular] = parts(t);
  double surface = meanSignal(diffuse, o_.max_range_m);
  if (t.specular_f0 > 0) {
    surface += std::exponential_distribution<double>(1.0)(glint_rng_) * meanSignal(specular, o_.max_range_m);
  }
  const double beneath = beneathSignal(t, o_.max_range_m);
  if (surface + beneath < 1.0) return std::numeric_limits<double>::infinity();
  if (beneath <= 0) return t.range_m;
  return (surface * t.range_m + beneath * t.beneath.time_range_m) / (surface + beneath);
}

int LidarLite::measure(double t_s, const LidarTarget& target) {
  // An echo too weak is no return; the noise stream is drawn for every pulse all the same.
  const double true_range_m = std::isfinite(target.range_m) ? echo(target) : target.range_m;
  last_echo_m_ = std::isfinite(true_range_m) ? true_range_m : 0.0;
  const LidarFaults& f = faults_;
  // The pulse travels what the faults make of the true range; the noise stream is drawn for
  // every reading, so a fault leaves the healthy readings' noise as it was.
  double range_m = true_range_m + f.bias_drift_m_per_s * t_s;
  if (f.spike_probability > 0 && std::uniform_real_distribution<double>()(fault_rng_) < f.spike_probability) {
    range_m += std::uniform_real_distribution<double>(0.0, f.spike_extra_m)(fault_rng_);
  }
  int raw_cm = healthy(range_m);
  if (dropouts_.active(t_s)) raw_cm = 0;
  if (inWindow(t_s, f.stuck_at_s, f.stuck_for_s)) raw_cm = last_raw_cm_;
  last_raw_cm_ = raw_cm;
  return raw_cm;
}

}  // namespace tunnelsim::sim
