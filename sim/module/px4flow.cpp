#include "sim/module/px4flow.hpp"

#include "sim/module/px4flow_kernels.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace tunnelsim::sim {
namespace {

using G = Px4FlowGeometry;
namespace k = px4flow_kernels;

inline uint32_t absDiff(int a, int b) { return static_cast<uint32_t>(std::abs(a - b)); }

struct Kernel {
  k::Match (*search)(const uint8_t*, const uint8_t*, int, int, int);
  void (*subpixel)(const uint8_t*, const uint8_t*, int, int, uint32_t*);
};

Kernel kernelFor(Px4FlowKernel kernel) {
  if (kernel == Px4FlowKernel::Avx2) return {k::searchAvx2, k::subpixelAvx2};
  return {k::searchScalar, k::subpixelScalar};
}

float subpixelX(int dir) { return (dir == 0 || dir == 1 || dir == 7) ? 0.5f : (dir == 3 || dir == 4 || dir == 5) ? -0.5f : 0.0f; }
float subpixelY(int dir) { return (dir == 1 || dir == 2 || dir == 3) ? 0.5f : (dir == 5 || dir == 6 || dir == 7) ? -0.5f : 0.0f; }

float clampFlow(float v, int search) {
  const float limit = search + 0.5f;
  return v < -limit ? -limit : v > limit ? limit : v;
}

}  // namespace

float px4flowFocalLengthPx(float focal_length_mm) {
  return focal_length_mm * (1000.0f / 24.0f);
}

uint32_t px4flowComputeDiff(const uint8_t* image, int x, int y, int row) {
  const int off = (y + 2) * row + (x + 2);
  uint32_t acc = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) acc += absDiff(image[off + c + r * row], image[off + c + (r + 1) * row]);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 4; ++r) acc += absDiff(image[off + c + r * row], image[off + c + 1 + r * row]);
  return acc;
}

namespace px4flow_kernels {

/// ABSDIFF: SAD of the 8×8 tile at image1[off1] against image2[off2].
uint32_t sad8x8(const uint8_t* image1, int off1, const uint8_t* image2, int off2) {
  uint32_t acc = 0;
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) acc += absDiff(image1[off1 + r * kRow + c], image2[off2 + r * kRow + c]);
  return acc;
}

Match searchScalar(const uint8_t* image1, const uint8_t* image2, int x, int y, int search) {
  Match best;
  for (int jj = -search; jj <= search; ++jj) {
    for (int ii = -search; ii <= search; ++ii) {
      const uint32_t d = sad8x8(image1, y * kRow + x, image2, (y + jj) * kRow + x + ii);
      if (d < best.sad) best = {d, ii, jj};  // strict: the first minimum in scan order wins
    }
  }
  return best;
}

/// __UHADD8 on one byte lane: truncating average.
inline int halve(int a, int b) { return (a + b) >> 1; }

/// compute_subpixel: SADs of the image1 tile against the 8 half-pixel neighbours of the image2
/// tile, each made of truncating averages (diagonals are averages of averages, as in firmware).
void subpixelScalar(const uint8_t* image1, const uint8_t* image2, int off1, int off2, uint32_t acc[8]) {
  for (int d = 0; d < 8; ++d) acc[d] = 0;
  for (int i = 0; i < 8; ++i) {
    for (int c = 0; c < 8; ++c) {
      auto p = [&](int dx, int dy) { return int(image2[off2 + c + dx + (i + dy) * kRow]); };
      const int s0 = halve(p(0, 0), p(1, 0));
      const int s1 = halve(p(0, 1), p(1, 1));
      const int s2 = halve(p(0, 0), p(0, 1));
      const int s3 = halve(p(0, 1), p(-1, 1));
      const int s4 = halve(p(0, 0), p(-1, 0));
      const int s5 = halve(p(0, -1), p(-1, -1));
      const int s6 = halve(p(0, 0), p(0, -1));
      const int s7 = halve(p(0, -1), p(1, -1));
      const int t1 = halve(s0, s1), t3 = halve(s3, s4), t5 = halve(s4, s5), t7 = halve(s7, s0);
      const int ref = image1[off1 + c + i * kRow];
      const int candidates[8] = {s0, t1, s2, t3, s4, t5, s6, t7};
      for (int d = 0; d < 8; ++d) acc[d] += absDiff(ref, candidates[d]);
    }
  }
}

}  // namespace px4flow_kernels

Px4FlowKernel px4flowResolveKernel(Px4FlowKernel kernel, const Px4FlowOptions& o) {
  const bool avx2 = o.search_size <= 8 && k::avx2Supported();
  if (kernel == Px4FlowKernel::Best) return avx2 ? Px4FlowKernel::Avx2 : Px4FlowKernel::Scalar;
  if (kernel == Px4FlowKernel::Avx2 && !avx2) return Px4FlowKernel::Scalar;
  return kernel;
}

const char* px4flowKernelName(Px4FlowKernel kernel) {
  switch (kernel) {
    case Px4FlowKernel::Best: return "best";
    case Px4FlowKernel::Scalar: return "scalar";
    case Px4FlowKernel::Avx2: return "avx2";
  }
  return "?";
}

FlowOutput px4flowComputeFlow(const uint8_t* image1, const uint8_t* image2, const GyroRates& gyro,
                              uint32_t dt_us, const Px4FlowOptions& o, Px4FlowDetail* detail,
                              Px4FlowKernel which) {
  const Kernel kernel = kernelFor(px4flowResolveKernel(which, o));
  const int S = o.search_size;
  const int row = G::kFrameSize;
  const int pix_lo = S + 1;
  const int pix_hi = G::kFrameSize - (S + 1) - G::kTileSize;
  const int pix_step = (pix_hi - pix_lo) / G::kNumBlocks + 1;

  int dirs_x[64], dirs_y[64], subdirs[64];
  int meancount = 0;
  int tile_index = 0;
  for (int j = pix_lo; j < pix_hi; j += pix_step) {
    for (int i = pix_lo; i < pix_hi; i += pix_step, ++tile_index) {
      Px4FlowTile tile;
      tile.x = i;
      tile.y = j;
      tile.diff = px4flowComputeDiff(image1, i, j, row);
      tile.featured = tile.diff >= uint32_t(o.feature_threshold);
      if (tile.featured) {
        const int base1 = j * row + i;
        const k::Match match = kernel.search(image1, image2, i, j, S);
        const uint32_t dist = match.sad;
        const int sum_x = match.dx, sum_y = match.dy;
        tile.sad = dist;
        tile.dx = sum_x;
        tile.dy = sum_y;
        if (dist < uint32_t(o.value_threshold)) {
          uint32_t acc[8];
          kernel.subpixel(image1, image2, base1, (j + sum_y) * row + i + sum_x, acc);
          uint32_t mindist = dist;
          int mindir = 8;
          for (int k = 0; k < 8; ++k) {
            if (acc[k] < mindist) {
              mindist = acc[k];
              mindir = k;
            }
          }
          tile.accepted = true;
          tile.subpixel_dir = mindir;
          dirs_x[meancount] = sum_x;
          dirs_y[meancount] = sum_y;
          subdirs[meancount] = mindir;
          ++meancount;
        }
      }
      if (detail && tile_index < 25) detail->tiles[tile_index] = tile;
    }
  }
  if (detail) detail->meancount = meancount;

  FlowOutput out;
  if (meancount <= 10) return out;  // flow 0, quality 0

  // BFLOW_HIST_FIL is off by default: plain mean of integer + half-pixel shifts, in float.
  float hist_x = 0.0f, hist_y = 0.0f;
  for (int h = 0; h < meancount; ++h) {
    hist_x += float(dirs_x[h]) + subpixelX(subdirs[h]);
    hist_y += float(dirs_y[h]) + subpixelY(subdirs[h]);
  }
  hist_x /= float(meancount);
  hist_y /= float(meancount);

  out.flow_x_px = hist_x;
  out.flow_y_px = hist_y;
  if (o.gyro_compensation) {
    // `hist + rate · (dt / 1e6) · f_px`, as the M4F build computes it: f_px · 1e-6 · rate
    // rounded at each step, then one fused multiply-add of dt onto the mean.
    const float px_per_rad_us = px4flowFocalLengthPx(o.focal_length_mm) * 1e-6f;
    const float dt = float(dt_us);
    if (std::fabs(gyro.y) > o.gyro_compensation_threshold) {
      out.flow_x_px = clampFlow(std::fma(dt, px_per_rad_us * gyro.y, hist_x), S);
    }
    if (std::fabs(gyro.x) > o.gyro_compensation_threshold) {
      out.flow_y_px = clampFlow(std::fma(-dt, px_per_rad_us * gyro.x, hist_y), S);
    }
  }
  out.quality = static_cast<uint8_t>(meancount * 255 / (G::kNumBlocks * G::kNumBlocks));
  return out;
}

FlowOutput Px4Flow::process(const cv::Mat& frame, const GyroRates& gyro, uint32_t dt_us) {
  if (frame.type() != CV_8U || frame.rows != G::kFrameSize || frame.cols != G::kFrameSize) {
    throw std::invalid_argument("Px4Flow::process(): expected a 64x64 8-bit frame");
  }
  frame.copyTo(current_);  // continuous, and ours to keep as the next image1
  FlowOutput out;
  if (!previous_.empty()) {  // the first frame only primes
    out = px4flowComputeFlow(previous_.ptr<uint8_t>(), current_.ptr<uint8_t>(), gyro, dt_us, options_);
  }
  std::swap(previous_, current_);
  return out;
}

}  // namespace tunnelsim::sim
