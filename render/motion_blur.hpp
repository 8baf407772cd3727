#pragma once
// Motion blur in image space: the mean of an image over a straight image motion, for views
// whose content moves as a whole during the exposure (a surface centimetres across, seen from
// a metre away), in place of one render per sub-exposure.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tunnelsim::render {

/// dst(x) = mean over s in [-1/2, 1/2] of src(x + s·motion_px), bilinear, edges clamped; with
/// one sample per half pixel of motion. `dst` is reused when it has the right size; it must not
/// be `src`.
void blurAlongMotion(const cv::Mat& src, const Eigen::Vector2d& motion_px, cv::Mat& dst);

}  // namespace tunnelsim::render
