#include "sim/random.hpp"

#include <cmath>

namespace tunnelsim::sim {

uint64_t streamSeed(uint64_t scenario_seed, std::string_view stream_name) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (char c : stream_name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  uint64_t z = scenario_seed ^ h;
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace tunnelsim::sim

namespace tunnelsim::sim {

const NormalTable& NormalTable::instance() {
  static const NormalTable table;  // immutable once built: shared by every thread
  return table;
}

NormalTable::NormalTable() {
  // q_[j] = Φ⁻¹((j + ½) / 2¹⁶) by Newton's method, sweeping out from the median so that each
  // quantile starts from its neighbour.
  constexpr int n = 1 << 16;
  auto solve = [](double p, double x) {
    for (int k = 0; k < 6; ++k) {
      const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
      x -= (cdf - p) / pdf;
    }
    return x;
  };
  double up = 0, down = 0;
  for (int j = n / 2; j < n; ++j) {
    up = solve((j + 0.5) / n, up);
    down = -up;  // symmetric: q[n-1-j] = -q[j]
    q_[j] = float(up);
    q_[n - 1 - j] = float(down);
  }
}

}  // namespace tunnelsim::sim
