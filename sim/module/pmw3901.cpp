#include "sim/module/pmw3901.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tunnelsim::sim {

double pmw3901FocalPx(const Pmw3901Options&) { return 17.5 / std::tan(21.0 * M_PI / 180.0); }

CameraOptions pmw3901Camera(const Pmw3901Options& chip, const CameraOptions& render) {
  CameraOptions c;
  c.surface_cache = render.surface_cache;
  c.motion_blur = render.motion_blur;
  c.motion_blur_px_per_sample = render.motion_blur_px_per_sample;
  c.motion_blur_max_samples = render.motion_blur_max_samples;
  c.window_px = 35;
  c.binning = 1;
  c.render_samples_per_binned_px = 1;
  c.pixel_pitch_um = chip.pixel_pitch_um;
  c.focal_length_mm = pmw3901FocalPx(chip) * chip.pixel_pitch_um * 1e-3;
  c.f_number = chip.f_number;
  c.focus_m = 0;  // "no lens focusing required": at 1.4 mm and f/2 everything beyond a few cm is sharp
  c.frame_rate_hz = chip.frame_rate_hz;
  c.full_well_e = chip.full_well_e;
  c.read_noise_e = chip.read_noise_e;
  c.conversion_gain_dn_per_e = 1024.0 / chip.full_well_e;  // the full well fills the ADC
  c.quantum_efficiency = chip.quantum_efficiency;
  c.auto_exposure.agc = false;
  c.auto_exposure.row_time_us = 100.0;
  c.auto_exposure.exposure_max_rows = std::max(1, static_cast<int>(std::lround(chip.max_shutter_s * 1e4)));
  return c;
}

Pmw3901::Pmw3901(Pmw3901Options options)
    : o_(std::move(options)), focal_px_(pmw3901FocalPx(o_)), counts_per_px_(o_.counts_per_rad / focal_px_) {}

int countFeatures(const cv::Mat& frame, int threshold_dn) {
  int features = 0;
  for (int y = 0; y + 1 < frame.rows; ++y) {
    const uint8_t* row = frame.ptr<uint8_t>(y);
    const uint8_t* below = frame.ptr<uint8_t>(y + 1);
    for (int x = 0; x + 1 < frame.cols; ++x) {
      features += std::abs(row[x + 1] - row[x]) + std::abs(below[x] - row[x]) >= threshold_dn;
    }
  }
  return features;
}

namespace {

/// Sum of absolute differences between `frame` and `reference` moved by (sx, sy), over the
/// pixels every shift of the search keeps inside both.
int64_t shiftedSad(const cv::Mat& frame, const cv::Mat& reference, int sx, int sy, int margin) {
  int64_t sad = 0;
  for (int y = margin; y < frame.rows - margin; ++y) {
    const uint8_t* now = frame.ptr<uint8_t>(y);
    const uint8_t* before = reference.ptr<uint8_t>(y - sy);
    for (int x = margin; x < frame.cols - margin; ++x) sad += std::abs(now[x] - before[x - sx]);
  }
  return sad;
}

/// The reference at (x − dx, y − dy), bilinear.
float shiftedAt(const cv::Mat& reference, int x, int y, double dx, double dy) {
  const double u = x - dx, v = y - dy;
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const float fx = float(u - x0), fy = float(v - y0);
  // At the window's last pixel the far neighbour's weight is 0: read the pixel itself instead.
  const int x1 = std::min(x0 + 1, reference.cols - 1), y1 = std::min(y0 + 1, reference.rows - 1);
  const auto p = [&](int yy, int xx) { return float(reference.at<uint8_t>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * p(y0, x0) + fx * p(y0, x1)) + fy * ((1 - fx) * p(y1, x0) + fx * p(y1, x1));
}

/// One Gauss-Newton step of the shift (Lucas-Kanade on the whole window): the correction that
/// best explains frame − reference moved by (dx, dy) by the moved reference's gradient.
bool refine(const cv::Mat& frame, const cv::Mat& reference, int margin, double& dx, double& dy) {
  double gxx = 0, gxy = 0, gyy = 0, bx = 0, by = 0;
  for (int y = margin; y < frame.rows - margin; ++y) {
    for (int x = margin; x < frame.cols - margin; ++x) {
      const float r = shiftedAt(reference, x, y, dx, dy);
      const float gx = 0.5f * (shiftedAt(reference, x + 1, y, dx, dy) - shiftedAt(reference, x - 1, y, dx, dy));
      const float gy = 0.5f * (shiftedAt(reference, x, y + 1, dx, dy) - shiftedAt(reference, x, y - 1, dx, dy));
      const float e = float(frame.at<uint8_t>(y, x)) - r;
      gxx += gx * gx, gxy += gx * gy, gyy += gy * gy;
      bx += gx * e, by += gy * e;
    }
  }
  const double det = gxx * gyy - gxy * gxy;
  if (det <= 0) return false;
  // frame ≈ R(x − d − δ) ≈ R(x − d) − ∇R·δ, so δ = −(GᵀG)⁻¹ Gᵀ e.
  const double step_x = -(gyy * bx - gxy * by) / det, step_y = -(gxx * by - gxy * bx) / det;
  dx += std::clamp(step_x, -1.0, 1.0);
  dy += std::clamp(step_y, -1.0, 1.0);
  return true;
}

}  // namespace

bool Pmw3901::match(const cv::Mat& frame, double& dx_px, double& dy_px) const {
  const int s = o_.search_px;
  const int margin = s + 2;  // room for the search, a sub-pixel step and the gradient
  int64_t best_sad = std::numeric_limits<int64_t>::max();
  int bx = 0, by = 0;
  for (int sy = -s; sy <= s; ++sy) {
    for (int sx = -s; sx <= s; ++sx) {
      const int64_t sad = shiftedSad(frame, reference_, sx, sy, margin);
      if (sad < best_sad) best_sad = sad, bx = sx, by = sy;
    }
  }
  if (std::abs(bx) == s || std::abs(by) == s) return false;  // the minimum may lie beyond the search
  dx_px = bx, dy_px = by;
  for (int i = 0; i < 2; ++i) {
    if (!refine(frame, reference_, margin, dx_px, dy_px)) return false;
  }
  return std::abs(dx_px - bx) <= 1 && std::abs(dy_px - by) <= 1;
}

Pmw3901Frame Pmw3901::onFrame(const cv::Mat& frame, double exposure_s, double dt_s, double range_m) {
  Pmw3901Frame f;
  f.features = countFeatures(frame, o_.feature_threshold_dn);
  double lo = 0, hi = 0;
  cv::minMaxLoc(frame, &lo, &hi);
  last_.squal = static_cast<uint8_t>(std::min(255, f.features / 4));
  last_.raw_data_sum = static_cast<uint8_t>(std::min(255.0, cv::sum(frame)[0] / 1024));
  last_.min_raw_data = static_cast<uint8_t>(lo);
  last_.max_raw_data = static_cast<uint8_t>(hi);
  last_.shutter = static_cast<uint16_t>(std::min(65535L, std::lround(exposure_s * o_.shutter_clock_hz)));
  double x = 0, y = 0;  // the shift from the reference frame
  if (!reference_.empty() && match(frame, x, y)) {
    f.dx_px = x - counted_x_px_;
    f.dy_px = y - counted_y_px_;
    const double rate_rad_s = std::hypot(f.dx_px, f.dy_px) / focal_px_ / dt_s;
    f.tracked = last_.squal >= o_.squal_min && range_m >= o_.min_range_m && rate_rad_s <= o_.max_rate_rad_s;
  }
  if (f.tracked) {
    sum_x_ += f.dx_px * counts_per_px_;
    sum_y_ += f.dy_px * counts_per_px_;
    counted_x_px_ = x, counted_y_px_ = y;
    moved_ = true;
  }
  // Small motions are measured against a reference kept until the view has moved a pixel
  // (so a slow drift is not lost to each frame's sub-pixel error), or tracking is lost.
  if (!f.tracked || std::hypot(x, y) >= 1.0) {
    frame.copyTo(reference_);
    counted_x_px_ = counted_y_px_ = 0;
  }
  return f;
}

namespace {

/// The whole counts of `sum` into an int16 register, the fraction left for the next read
/// (beyond the register's range the excess is lost).
int16_t takeCounts(double& sum) {
  const double whole = std::trunc(sum);
  sum -= whole;
  return static_cast<int16_t>(std::clamp(whole, double(std::numeric_limits<int16_t>::min()),
                                         double(std::numeric_limits<int16_t>::max())));
}

}  // namespace

estimator::MotionBurst Pmw3901::readBurst() {
  estimator::MotionBurst b = last_;
  // Bit 7 is the motion flag; bits 5 and 4 read set in run mode (the Crazyflie's driver counts
  // a burst whose motion byte is 0xB0).
  b.motion = moved_ ? 0xB0 : 0x30;
  b.delta_x = takeCounts(sum_x_);
  b.delta_y = takeCounts(sum_y_);
  moved_ = false;
  return b;
}

}  // namespace tunnelsim::sim
