#include "render/water.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::render {

double surfaceSpeed(const Material& m, double y_m) {
  const double xi = std::min(1.0, std::abs(y_m) / m.flow_half_width_m);
  return m.flow_mps * (1.0 - (1.0 - m.flow_bank_share) * xi * xi);
}

bool shears(const Material& m) { return m.flow_mps != 0 && m.flow_bank_share != 1; }

std::array<FlowPhase, 2> flowPhases(const Material& m, double time_s) {
  if (!shears(m)) return {FlowPhase{}, FlowPhase{0, 0, Eigen::Vector2d::Zero()}};
  const double cycles = time_s / m.flow_renewal_s;
  std::array<FlowPhase, 2> out;
  for (int k = 0; k < 2; ++k) {
    const double c = cycles + 0.5 * k, generation = std::floor(c), s = c - generation;
    // Each reset jumps to another patch of the lattice, metres away along v (16 in turn).
    const double patch = std::fmod(2 * generation + k, 32.0);
    out[k] = {s * m.flow_renewal_s, 1.0 - std::abs(2.0 * s - 1.0), {0.0, 3.7 * (patch < 0 ? patch + 32 : patch)}};
  }
  return out;
}

Eigen::Vector2d carriedCoordinate(const Material& m, const FlowPhase& p, const Eigen::Vector2d& surface_m,
                                  double y_m, double time_s) {
  const double deviation = surfaceSpeed(m, y_m) - m.flow_mps;
  return surface_m + p.shift_m - Eigen::Vector2d(m.flow_mps * time_s + deviation * p.age_s, 0.0);
}

}  // namespace tunnelsim::render
