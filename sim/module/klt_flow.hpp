#pragma once
// The flow of PX4's Gazebo simulation (PX4/OpticalFlow `OpticalFlowOpenCV`): pyramidal
// Lucas-Kanade on up to 20 FAST corners, outliers beyond 1.645 σ dropped, quality from the
// inlier share. Here so users can see how far a generic simulator's flow is from the firmware's.

#include <vector>

#include "sim/module/flow_method.hpp"

namespace tunnelsim::sim {

struct KltOptions {
  int num_features = 20;        ///< features tracked
  int window_px = 9;            ///< LK window side
  int pyramid_levels = 3;       ///< LK maxLevel
  int fast_threshold = 10;      ///< FAST corner threshold for re-detection
  int detection_bins = 4;       ///< re-detect in bins × bins cells, strongest corner per cell
  double inlier_sigma = 1.645;  ///< keep displacements within this many σ of the mean
};

class KltFlow final : public FlowMethod {
 public:
  explicit KltFlow(KltOptions options) : options_(options) {}
  FlowOutput process(const cv::Mat& frame, const GyroRates& gyro, uint32_t dt_us) override;

 private:
  void redetect(const cv::Mat& frame);
  KltOptions options_;
  cv::Mat previous_;
  std::vector<cv::Point2f> features_;
};

}  // namespace tunnelsim::sim
