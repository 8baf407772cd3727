#pragma once
// The PX4Flow board as its logger sees it: the flow firmware with its gyro read, the integral
// frame behind its I2C register, its uint32 microsecond boot clock, and resets.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

#include "sim/module/faults.hpp"
#include "sim/module/klt_flow.hpp"
#include "sim/module/pmw3901.hpp"
#include "sim/module/px4flow.hpp"
#include "sim/module/px4flow_gyro.hpp"
#include "sim/module/px4flow_i2c.hpp"

namespace tunnelsim::sim {

/// The PX4Flow board running its firmware's flow or PX4 Gazebo's, or a PMW3901 chip in its place.
enum class FlowMethodKind { Px4Flow, Klt, Pmw3901 };

struct FlowOptions {
  FlowMethodKind method = FlowMethodKind::Px4Flow;  ///< px4flow (firmware), klt (PX4 Gazebo) or pmw3901
  Px4FlowOptions px4flow;                           ///< firmware parameters
  KltOptions klt;                                   ///< OpenCV tracker parameters
  Pmw3901Options pmw3901;                           ///< the PMW3901 chip and its camera
};

std::unique_ptr<FlowMethod> makeFlowMethod(const FlowOptions& options);
/// The method's name in a config: px4flow, klt or pmw3901.
const char* flowMethodName(FlowMethodKind method);

class Px4FlowBoard {
 public:
  /// `gyro`: its range setting (GYRO_SENS_DPS) and the temperature the board reports.
  Px4FlowBoard(FlowOptions flow, const GyroOptions& gyro, Px4FlowFaults faults);

  /// Whether the board runs at t: false from a reset until it has booted again.
  bool up(int64_t t_us) const;
  /// True once, for the first time asked at or after a reset's end: the camera restarts then.
  bool rebootedBy(int64_t t_us);
  /// When the main loop that waits for the frame at t read the gyro: at its top, soon after the
  /// last frame the board received (across a frame the DMA lost, it waited for two).
  int64_t gyroReadTime_us(int64_t t_us) const;
  /// One camera frame at run time t, with the gyro registers the main loop read before it:
  /// gyro_read, compute_flow against the previous frame it received (over the camera's interval
  /// between the two), then update_TX_buffer stamped with the board's clock.
  FlowOutput onFrame(int64_t t_us, const cv::Mat& frame, const GyroRegisters& gyro);
  /// A board up since before the run (Px4FlowFaults::boot_time_s) has read its gyro at rest once
  /// a frame all that while: its offsets settled on `at_rest`.
  void settleGyro(const GyroRegisters& at_rest, double frame_rate_hz);
  /// A read of register 0x16 (see IntegralAccumulator::beginRead).
  I2cIntegralFrame beginRead() { return integral_.beginRead(); }
  void endRead(int bytes) { integral_.endRead(bytes); }
  /// The board's boot clock at run time t: µs since power-up, as uint32 (it wraps).
  uint32_t clock_us(int64_t t_us) const;

 private:
  FlowOptions flow_options_;
  Px4FlowFaults faults_;
  std::unique_ptr<FlowMethod> flow_;
  Px4FlowGyroRead gyro_read_;
  IntegralAccumulator integral_;
  int64_t power_up_us_;           ///< run time of the last power-up (negative: before the run)
  int64_t last_frame_us_ = 0;     ///< run time of the last frame the firmware received
  bool rebooted_ = false;
};

}  // namespace tunnelsim::sim
