#pragma once
// Named random streams: each consumer derives its own seed from the scenario seed and its
// name, so adding a sensor does not change another sensor's noise.

#include <cstdint>
#include <string_view>

namespace tunnelsim::sim {

/// SplitMix64 of the scenario seed mixed with the FNV-1a hash of the stream's name.
uint64_t streamSeed(uint64_t scenario_seed, std::string_view stream_name);

}  // namespace tunnelsim::sim

namespace tunnelsim::sim {

/// Standard normal draws by inverse-CDF lookup: 2^16 equiprobable quantiles indexed by 16
/// random bits. Exact in distribution to within the table's resolution (tails cut at ±4.3σ,
/// probability 2e-5), and a few times faster than a Ziggurat: camera noise needs 4096 draws
/// a frame, 400 frames a second.
class NormalTable {
 public:
  static const NormalTable& instance();
  /// Fills `out` with n draws, two per 32 random bits of `next()`.
  template <class Bits>
  void fill(float* out, int n, Bits&& next) const {
    for (int i = 0; i + 1 < n; i += 2) {
      const uint32_t b = next();
      out[i] = q_[b & 0xFFFFu];
      out[i + 1] = q_[b >> 16];
    }
    if (n % 2) out[n - 1] = q_[next() & 0xFFFFu];
  }

 private:
  NormalTable();
  float q_[1 << 16];
};

}  // namespace tunnelsim::sim
