#include "sim/module/lens.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace tunnelsim::sim {

ThinLens ThinLens::of(const CameraOptions& c) { return {c.focal_length_mm * 1e-3, c.f_number, c.focus_m}; }

double ThinLens::blurDiameter_m(double depth_m) const {
  if (focus_m <= 0) return 0;
  const double f = focal_length_m, s = focus_m;
  return apertureDiameter_m() * f * std::fabs(depth_m - s) / (depth_m * (s - f));
}

double ThinLens::nearLimit_m(double blur_m) const {
  if (focus_m <= 0) return 0;
  // Solving blurDiameter_m(d) = c for d < s: d = A·f·s / (A·f + c·(s − f)).
  const double af = apertureDiameter_m() * focal_length_m;
  return af * focus_m / (af + blur_m * (focus_m - focal_length_m));
}

double ThinLens::farLimit_m(double blur_m) const {
  if (focus_m <= 0) return std::numeric_limits<double>::infinity();
  const double af = apertureDiameter_m() * focal_length_m;
  const double den = af - blur_m * (focus_m - focal_length_m);
  return den <= 0 ? std::numeric_limits<double>::infinity() : af * focus_m / den;
}

double fieldOfView_deg(double window_m, double focal_length_m) {
  return 2 * std::atan(0.5 * window_m / focal_length_m) * 180 / M_PI;
}

double discDiameter_px(int k) { return k == 0 ? 0.0 : std::pow(std::sqrt(2.0), k - 1); }

namespace {

/// The share of each tap's square inside a disc of radius r (16 × 16 points a tap), normalised.
cv::Mat coverage(double r, int half) {
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F);
  constexpr int sub = 16;
  for (int y = -half; y <= half; ++y) {
    for (int x = -half; x <= half; ++x) {
      int inside = 0;
      for (int j = 0; j < sub; ++j) {
        for (int i = 0; i < sub; ++i) {
          const double u = x - 0.5 + (i + 0.5) / sub, v = y - 0.5 + (j + 0.5) / sub;
          inside += u * u + v * v <= r * r;
        }
      }
      k.at<float>(y + half, x + half) = float(inside);
    }
  }
  const double total = cv::sum(k)[0];
  if (total == 0) k.at<float>(half, half) = 1;
  return k / std::max(total, 1.0);
}

/// A kernel's second moment along x, in samples².
double secondMoment(const cv::Mat& k) {
  const int half = k.cols / 2;
  double m = 0;
  for (int y = 0; y < k.rows; ++y) {
    for (int x = 0; x < k.cols; ++x) m += k.at<float>(y, x) * double((x - half) * (x - half));
  }
  return m;
}

}  // namespace

double discSecondMoment_px2(double diameter_px) { return diameter_px * diameter_px / 16; }

cv::Mat discKernel(double diameter_px) {
  if (diameter_px <= 0) return cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f));
  // Rasterised as it is, a disc a few samples wide has the wrong spread (too little below one
  // sample, 60 % too much at two): its radius is set so that the kernel's second moment is the
  // disc's, r²/4 along each axis.
  const double target = discSecondMoment_px2(diameter_px);
  const int half = static_cast<int>(std::ceil(0.5 * diameter_px + 0.5));
  // Wide, the rasterised disc's spread is the disc's plus a tap's own 1/12: take that out of the
  // radius and be done (within 0.2 % from 16 samples on).
  if (diameter_px >= 16) return coverage(std::sqrt(0.25 * diameter_px * diameter_px - 1.0 / 3.0), half);
  double lo = 0, hi = 0.5 * diameter_px + 1;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (secondMoment(coverage(mid, half)) < target ? lo : hi) = mid;
  }
  // Coverage steps as the radius crosses its sub-sample points: mix the kernels either side.
  const cv::Mat below = coverage(lo, half), above = coverage(hi, half);
  const double m_below = secondMoment(below), m_above = secondMoment(above);
  const double a = m_above > m_below ? (target - m_below) / (m_above - m_below) : 1.0;
  return (1 - a) * below + a * above;
}

LensOptics::LensOptics(const CameraOptions& camera, const render::Intrinsics& render, int samples_per_binned_px)
    : lens_(ThinLens::of(camera)),
      samples_per_binned_px_(samples_per_binned_px),
      sample_pitch_m_(camera.pixel_pitch_um * 1e-6 * camera.binning / samples_per_binned_px),
      vignetting_(camera.natural_vignetting) {
  if (!vignetting_) return;
  falloff_.create(render.height, render.width, CV_32F);
  for (int y = 0; y < render.height; ++y) {
    for (int x = 0; x < render.width; ++x) {
      const double u = (x + 0.5 - render.cx) / render.fx, v = (y + 0.5 - render.cy) / render.fy;
      const double cos2 = 1 / (1 + u * u + v * v);
      falloff_.at<float>(y, x) = float(cos2 * cos2);
    }
  }
}

void LensOptics::apply(cv::Mat& radiance, const cv::Mat& depth_m) {
  if (lens_.focus_m > 0) defocus(radiance, depth_m);
  if (vignetting_) cv::multiply(radiance, falloff_, radiance);
}

void LensOptics::defocus(cv::Mat& radiance, const cv::Mat& depth_m) {
  diameter_px_.create(depth_m.size(), CV_32F);
  const double max_diameter_px = 2.0 * std::max(depth_m.rows, depth_m.cols);
  float lo = std::numeric_limits<float>::max(), hi = 0;
  for (int i = 0; i < depth_m.rows * depth_m.cols; ++i) {
    // A circle wider than twice the view spreads it into little more than its mean.
    const float d = float(std::min(lens_.blurDiameter_m(depth_m.ptr<float>()[i]) / sample_pitch_m_, max_diameter_px));
    diameter_px_.ptr<float>()[i] = d;
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  if (hi == 0) return;
  const int s = samples_per_binned_px_;
  if (s == 1 || lo < s) {
    blurByLadder(radiance, diameter_px_, lo, hi);
    return;
  }
  // Every blur circle a binned pixel or more across: drawn in the binned image, which is what
  // the chip's binning keeps of the samples (the mean of each s × s; a disc that wide leaves
  // little above the binned image's resolution), and handed back a binned pixel to each s × s.
  const cv::Size binned(radiance.cols / s, radiance.rows / s);
  cv::resize(radiance, binned_, binned, 0, 0, cv::INTER_AREA);
  cv::resize(diameter_px_, binned_diameter_px_, binned, 0, 0, cv::INTER_AREA);
  binned_diameter_px_ *= 1.0 / s;
  blurByLadder(binned_, binned_diameter_px_, lo / s, hi / s);
  cv::resize(binned_, radiance, radiance.size(), 0, 0, cv::INTER_NEAREST);
}

void LensOptics::blurByLadder(cv::Mat& image, const cv::Mat& diameter_px, float lo, float hi) {
  // The ladder's rungs that bracket every sample's diameter: k such that disc(k) ≤ d < disc(k+1).
  auto rung = [](float d) {
    int k = 0;
    while (discDiameter_px(k + 1) <= d) ++k;
    return k;
  };
  const int first = rung(lo), last = rung(hi) + 1;
  while (int(kernels_.size()) <= last) kernels_.push_back(discKernel(discDiameter_px(int(kernels_.size()))));
  image.copyTo(sharp_);
  for (int k = first; k < last; ++k) {
    // Samples whose diameter falls between rungs k and k+1 blend the two blurred images.
    const double d0 = discDiameter_px(k), d1 = discDiameter_px(k + 1);
    if (k == first) cv::filter2D(sharp_, below_, CV_32F, kernels_[k], cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    cv::filter2D(sharp_, above_, CV_32F, kernels_[k + 1], cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    for (int i = 0; i < image.rows * image.cols; ++i) {
      const float d = diameter_px.ptr<float>()[i];
      if (d < d0 || (d >= d1 && k + 1 < last)) continue;
      // The weight that gives the blend the disc's own second moment, d²/16.
      const float w = float(std::clamp((d * d - d0 * d0) / (d1 * d1 - d0 * d0), 0.0, 1.0));
      image.ptr<float>()[i] = (1 - w) * below_.ptr<float>()[i] + w * above_.ptr<float>()[i];
    }
    std::swap(below_, above_);
  }
}

}  // namespace tunnelsim::sim
