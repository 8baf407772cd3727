#include "sim/module/klt_flow.hpp"

#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/video/tracking.hpp>

namespace tunnelsim::sim {

void KltFlow::redetect(const cv::Mat& frame) {
  const int bins = options_.detection_bins;
  const int cell_w = frame.cols / bins, cell_h = frame.rows / bins;
  std::vector<bool> occupied(bins * bins, false);
  for (const cv::Point2f& p : features_) {
    const int bx = std::min(int(p.x) / cell_w, bins - 1), by = std::min(int(p.y) / cell_h, bins - 1);
    occupied[by * bins + bx] = true;
  }
  std::vector<cv::KeyPoint> corners;
  cv::FAST(frame, corners, options_.fast_threshold, true);
  // Strongest corner of every empty cell, strongest cells first, until the set is full.
  std::vector<cv::KeyPoint> best(bins * bins);
  for (const cv::KeyPoint& k : corners) {
    const int bx = std::min(int(k.pt.x) / cell_w, bins - 1), by = std::min(int(k.pt.y) / cell_h, bins - 1);
    cv::KeyPoint& b = best[by * bins + bx];
    if (!occupied[by * bins + bx] && k.response > b.response) b = k;
  }
  std::vector<cv::KeyPoint> fresh;
  for (const cv::KeyPoint& k : best)
    if (k.response > 0) fresh.push_back(k);
  std::stable_sort(fresh.begin(), fresh.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  for (const cv::KeyPoint& k : fresh) {
    if (int(features_.size()) >= options_.num_features) break;
    features_.push_back(k.pt);
  }
}

FlowOutput KltFlow::process(const cv::Mat& frame, const GyroRates&, uint32_t) {
  FlowOutput out;
  if (previous_.empty() || features_.empty()) {
    previous_ = frame.clone();
    features_.clear();
    redetect(previous_);
    return out;
  }
  std::vector<cv::Point2f> tracked;
  std::vector<uchar> status;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(previous_, frame, features_, tracked, status, error,
                           cv::Size(options_.window_px, options_.window_px), options_.pyramid_levels);
  std::vector<cv::Point2f> moves, kept;
  for (size_t i = 0; i < features_.size(); ++i) {
    const cv::Point2f& p = tracked[i];
    if (!status[i] || p.x < 0 || p.y < 0 || p.x >= frame.cols || p.y >= frame.rows) continue;
    moves.push_back(p - features_[i]);
    kept.push_back(p);
  }
  if (!moves.empty()) {
    // Mean and σ of each axis separately.
    cv::Scalar mx, sx, my, sy;
    std::vector<cv::Mat> axes;
    cv::split(cv::Mat(moves), axes);
    cv::meanStdDev(axes[0], mx, sx);
    cv::meanStdDev(axes[1], my, sy);
    double sum_x = 0, sum_y = 0;
    int inliers = 0;
    for (const cv::Point2f& d : moves) {
      if (std::abs(d.x - mx[0]) <= options_.inlier_sigma * sx[0] + 1e-6 &&
          std::abs(d.y - my[0]) <= options_.inlier_sigma * sy[0] + 1e-6) {
        sum_x += d.x;
        sum_y += d.y;
        ++inliers;
      }
    }
    if (inliers > 0) {
      out.flow_x_px = float(sum_x / inliers);
      out.flow_y_px = float(sum_y / inliers);
      out.quality = static_cast<uint8_t>(std::lround(255.0 * std::min(inliers, options_.num_features) /
                                                     options_.num_features));
    }
  }
  features_ = kept;
  previous_ = frame.clone();
  redetect(previous_);
  return out;
}

}  // namespace tunnelsim::sim
