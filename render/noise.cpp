#include "render/noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tunnelsim::render {
namespace {

uint32_t latticeHash(uint32_t x, uint32_t y, uint32_t layer) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ layer * 0xcb1ab31fu;
  h ^= h >> 16, h *= 0x7feb352du, h ^= h >> 15, h *= 0x846ca68bu, h ^= h >> 16;
  return h;
}

constexpr double kNoiseStd = 0.45238;  // NOISE_STD in the shader: σ of one octave

/// Sample points spread over ~60 lattice cells a side, off the lattice's own axes.
template <typename F>
void forSamplePoints(F&& f) {
  constexpr int kSide = 256;
  for (int i = 0; i < kSide; ++i) {
    for (int j = 0; j < kSide; ++j) f(0.2371 * i + 0.0113 * j, 0.2419 * j + 0.0071 * i);
  }
}

double stddev(const std::vector<double>& v) {
  double mean = 0, sq = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  for (double x : v) sq += (x - mean) * (x - mean);
  return std::sqrt(sq / (v.size() - 1));
}

}  // namespace

double valueNoise(double px, double py, uint32_t layer) {
  const double fx = std::floor(px), fy = std::floor(py);
  const uint32_t ix = uint32_t(int32_t(fx)), iy = uint32_t(int32_t(fy));
  auto corner = [&](uint32_t dx, uint32_t dy) { return latticeHash(ix + dx, iy + dy, layer) / 4294967295.0 * 2 - 1; };
  auto fade = [](double f) { return f * f * f * (f * (f * 6 - 15) + 10); };
  const double u = fade(px - fx), v = fade(py - fy);
  const double a = corner(0, 0), b = corner(1, 0), c = corner(0, 1), d = corner(1, 1);
  return a + (b - a) * u + (c - a) * v + (a - b - c + d) * u * v;
}

double patchField(double u_m, double v_m, double scale_m, uint32_t layer) {
  const double x = u_m / scale_m, y = v_m / scale_m;
  return (valueNoise(x, y, layer) + valueNoise(x / 2, y / 2, layer + 1)) / (std::sqrt(2.0) * kNoiseStd);
}

double patchThreshold(double share, uint32_t layer) {
  if (share <= 0) return 1e9;
  if (share >= 1) return -1e9;
  std::vector<double> field;
  forSamplePoints([&](double x, double y) { field.push_back(patchField(x, y, 1.0, layer)); });
  const size_t k = std::min(field.size() - 1, size_t((1.0 - share) * field.size()));
  std::nth_element(field.begin(), field.begin() + k, field.end());
  return field[k];
}

double binnedNoiseStdRatio(int k, uint32_t layer) {
  std::vector<double> points, means;
  forSamplePoints([&](double x, double y) {
    double sum = 0;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) sum += valueNoise(x * k + i, y * k + j, layer);
    points.push_back(valueNoise(x * k, y * k, layer));
    means.push_back(sum / (k * k));
  });
  return stddev(means) / stddev(points);
}

}  // namespace tunnelsim::render
