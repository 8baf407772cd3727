#pragma once
// One camera frame in, one flow measurement out: the interface every flow emulator shares.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

namespace tunnelsim::sim {

/// Gyro rates in the camera frame (rad/s), as the flow firmware reads them for one frame.
struct GyroRates {
  float x = 0, y = 0, z = 0;
};

/// Flow of the latest frame against the previous one, in binned pixels, and its quality.
struct FlowOutput {
  float flow_x_px = 0;
  float flow_y_px = 0;
  uint8_t quality = 0;  ///< 0 = no valid flow
};

class FlowMethod {
 public:
  virtual ~FlowMethod() = default;
  /// `frame`: 8-bit single channel; `dt_us`: time since the previous frame. The first frame
  /// only primes the method and returns quality 0.
  virtual FlowOutput process(const cv::Mat& frame, const GyroRates& gyro, uint32_t dt_us) = 0;
};

}  // namespace tunnelsim::sim
