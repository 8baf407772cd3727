#pragma once
// The two inner loops of compute_flow, per kernel: the integer SAD search of one tile and the
// SADs of its eight half-pixel neighbours. Internal to px4flow.cpp and its SIMD sibling.

#include <cstdint>

namespace tunnelsim::sim::px4flow_kernels {

inline constexpr int kRow = 64;  ///< frame row stride (FRAME_SIZE)

/// Best integer shift of one 8×8 tile: the first minimum SAD in scan order (dy outer, dx inner).
struct Match {
  uint32_t sad = 0xFFFFFFFFu;
  int dx = 0, dy = 0;
};

Match searchScalar(const uint8_t* image1, const uint8_t* image2, int x, int y, int search);
void subpixelScalar(const uint8_t* image1, const uint8_t* image2, int off1, int off2, uint32_t acc[8]);

bool avx2Supported();
/// Needs search <= 8 (the 17 shifts of one row fit two MPSADBW lanes and one PSADBW).
Match searchAvx2(const uint8_t* image1, const uint8_t* image2, int x, int y, int search);
void subpixelAvx2(const uint8_t* image1, const uint8_t* image2, int off1, int off2, uint32_t acc[8]);

}  // namespace tunnelsim::sim::px4flow_kernels
