// compute_flow's SAD loops with AVX2, for x86-64 CPUs that have it (chosen at run time; the
// functions carry their own target attribute, so nothing else in the program needs AVX2).
// Same sums as the scalar kernel, exactly: sums of absolute byte differences are integers.

#include "sim/module/px4flow_kernels.hpp"

#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TUNNELSIM_AVX2 1
#endif

namespace tunnelsim::sim::px4flow_kernels {

#ifdef TUNNELSIM_AVX2

bool avx2Supported() { return __builtin_cpu_supports("avx2"); }

namespace {

__attribute__((target("avx2"))) inline __m128i load8(const uint8_t* p) {
  return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
}

/// __UHADD8 per byte: the rounding average minus the bit it rounded up.
__attribute__((target("avx2"))) inline __m128i halve(__m128i a, __m128i b) {
  return _mm_sub_epi8(_mm_avg_epu8(a, b), _mm_and_si128(_mm_xor_si128(a, b), _mm_set1_epi8(1)));
}

/// Sum of both 64-bit SAD halves.
__attribute__((target("avx2"))) inline uint32_t sad16(__m128i a, __m128i b) {
  const __m128i s = _mm_sad_epu8(a, b);
  return uint32_t(_mm_cvtsi128_si32(s) + _mm_extract_epi16(s, 4));
}

}  // namespace

// For one dy, the 17 SADs of dx = -8..8 are: 16 u16 lanes from MPSADBW (lane k: dx = k - 8;
// two 4-byte halves of the tile row, lane 0 over row bytes 0..15, lane 1 over bytes 8..23)
// plus PSADBW for dx = +8. The first minimum in scan order is the least (dy, dx) among the
// lanes holding the overall minimum, each lane remembering the first dy it reached it at.
__attribute__((target("avx2"))) Match searchAvx2(const uint8_t* image1, const uint8_t* image2, int x,
                                                 int y, int search) {
  __m256i tile[8];
  __m128i tile_low[8];
  for (int r = 0; r < 8; ++r) {
    long long row;
    std::memcpy(&row, image1 + (y + r) * kRow + x, 8);
    tile[r] = _mm256_set1_epi64x(row);
    tile_low[r] = _mm_set_epi64x(0, row);
  }
  // Shifts beyond ±search never win.
  alignas(32) uint16_t outside[16];
  for (int k = 0; k < 16; ++k) outside[k] = (k - 8 < -search || k - 8 > search) ? 0xFFFF : 0;
  const __m256i excluded = _mm256_load_si256(reinterpret_cast<const __m256i*>(outside));
  const bool last_lane = search >= 8;

  __m256i best = _mm256_set1_epi16(-1), best_dy = _mm256_setzero_si256();
  uint32_t best_last = 0xFFFFFFFFu;
  int best_last_dy = 0;
  for (int dy = -search; dy <= search; ++dy) {
    const uint8_t* base = image2 + (y + dy) * kRow + x - 8;
    __m256i acc = _mm256_setzero_si256();
    __m128i acc_last = _mm_setzero_si128();
    for (int r = 0; r < 8; ++r) {
      const uint8_t* row = base + r * kRow;
      const __m256i bytes = _mm256_permute4x64_epi64(
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row)), 0x94);  // qwords 0 1 | 1 2
      acc = _mm256_add_epi16(acc, _mm256_mpsadbw_epu8(bytes, tile[r], 0x00));  // bytes 0..3 of the tile
      acc = _mm256_add_epi16(acc, _mm256_mpsadbw_epu8(bytes, tile[r], 0x2d));  // bytes 4..7, 4 along
      acc_last = _mm_add_epi64(acc_last, _mm_sad_epu8(load8(row + 16), tile_low[r]));
    }
    acc = _mm256_or_si256(acc, excluded);
    const __m256i lower = _mm256_min_epu16(acc, best);
    const __m256i improved = _mm256_andnot_si256(_mm256_cmpeq_epi16(lower, best), _mm256_set1_epi16(-1));
    best = lower;
    best_dy = _mm256_blendv_epi8(best_dy, _mm256_set1_epi16(short(dy + search)), improved);
    const uint32_t last = uint32_t(_mm_cvtsi128_si32(acc_last));
    if (last_lane && last < best_last) {
      best_last = last;
      best_last_dy = dy + search;
    }
  }

  alignas(32) uint16_t sads[16], dys[16];
  _mm256_store_si256(reinterpret_cast<__m256i*>(sads), best);
  _mm256_store_si256(reinterpret_cast<__m256i*>(dys), best_dy);
  uint32_t minimum = best_last;
  for (int k = 0; k < 16; ++k) minimum = sads[k] < minimum ? sads[k] : minimum;
  int first = 1 << 30;  // (dy index) * 17 + dx index of the first minimum in scan order
  for (int k = 0; k < 16; ++k) {
    if (sads[k] == minimum && dys[k] * 17 + k < first) first = dys[k] * 17 + k;
  }
  if (last_lane && best_last == minimum && best_last_dy * 17 + 16 < first) first = best_last_dy * 17 + 16;
  return {minimum, first % 17 - 8, first / 17 - search};
}

__attribute__((target("avx2"))) void subpixelAvx2(const uint8_t* image1, const uint8_t* image2, int off1,
                                                  int off2, uint32_t acc[8]) {
  for (int d = 0; d < 8; ++d) acc[d] = 0;
  // Two tile rows per register (low and high 8 bytes). For image2 row y, l/c/r are the 8
  // pixels starting one left of, at, and one right of the tile's column.
  auto pair = [&](const uint8_t* p, int row) {
    return _mm_unpacklo_epi64(load8(p + row * kRow), load8(p + (row + 1) * kRow));
  };
  const uint8_t* p2 = image2 + off2;
  for (int i = 0; i < 8; i += 2) {
    const __m128i ref = pair(image1 + off1, i);
    const __m128i ul = pair(p2 - 1, i - 1), uc = pair(p2, i - 1), ur = pair(p2 + 1, i - 1);
    const __m128i ml = pair(p2 - 1, i), mc = pair(p2, i), mr = pair(p2 + 1, i);
    const __m128i dl = pair(p2 - 1, i + 1), dc = pair(p2, i + 1), dr = pair(p2 + 1, i + 1);
    const __m128i s0 = halve(mc, mr), s1 = halve(dc, dr), s2 = halve(mc, dc), s3 = halve(dc, dl);
    const __m128i s4 = halve(mc, ml), s5 = halve(uc, ul), s6 = halve(mc, uc), s7 = halve(uc, ur);
    const __m128i candidates[8] = {s0, halve(s0, s1), s2, halve(s3, s4), s4, halve(s4, s5), s6, halve(s7, s0)};
    for (int d = 0; d < 8; ++d) acc[d] += sad16(ref, candidates[d]);
  }
}

#else  // no AVX2 on this target: px4flowResolveKernel never picks these

bool avx2Supported() { return false; }
Match searchAvx2(const uint8_t* image1, const uint8_t* image2, int x, int y, int search) {
  return searchScalar(image1, image2, x, y, search);
}
void subpixelAvx2(const uint8_t* image1, const uint8_t* image2, int off1, int off2, uint32_t acc[8]) {
  subpixelScalar(image1, image2, off1, off2, acc);
}

#endif

}  // namespace tunnelsim::sim::px4flow_kernels
