#include "render/motion_blur.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::render {

void blurAlongMotion(const cv::Mat& src, const Eigen::Vector2d& motion_px, cv::Mat& dst) {
  CV_Assert(src.type() == CV_32F && src.data != dst.data);
  dst.create(src.size(), CV_32F);
  const int samples = std::clamp(static_cast<int>(std::ceil(2.0 * motion_px.norm())), 1, 256);
  if (samples == 1) {  // under half a pixel of motion: the one sample is the image itself
    src.copyTo(dst);
    return;
  }
  dst.setTo(0.0);
  const int w = src.cols, h = src.rows;
  for (int i = 0; i < samples; ++i) {
    const double s = (i + 0.5) / samples - 0.5;
    const double ox = s * motion_px.x(), oy = s * motion_px.y();
    // One shift for the whole image: split into whole pixels and bilinear weights once.
    const int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
    const float fx = float(ox - ix), fy = float(oy - iy);
    const float w00 = (1 - fx) * (1 - fy) / samples, w10 = fx * (1 - fy) / samples;
    const float w01 = (1 - fx) * fy / samples, w11 = fx * fy / samples;
    // Columns whose both taps are inside the image need no clamping (and vectorise).
    const int inner0 = std::clamp(-ix, 0, w), inner1 = std::clamp(w - 1 - ix, inner0, w);
    for (int y = 0; y < h; ++y) {
      const float* r0 = src.ptr<float>(std::clamp(y + iy, 0, h - 1));
      const float* r1 = src.ptr<float>(std::clamp(y + iy + 1, 0, h - 1));
      float* out = dst.ptr<float>(y);
      auto clamped = [&](int x) {
        const int x0 = std::clamp(x + ix, 0, w - 1), x1 = std::clamp(x + ix + 1, 0, w - 1);
        out[x] += w00 * r0[x0] + w10 * r0[x1] + w01 * r1[x0] + w11 * r1[x1];
      };
      for (int x = 0; x < inner0; ++x) clamped(x);
      for (int x = inner0; x < inner1; ++x) {
        const int x0 = x + ix;
        out[x] += w00 * r0[x0] + w10 * r0[x0 + 1] + w01 * r1[x0] + w11 * r1[x0 + 1];
      }
      for (int x = inner1; x < w; ++x) clamped(x);
    }
  }
}

}  // namespace tunnelsim::render
