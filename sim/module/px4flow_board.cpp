#include "sim/module/px4flow_board.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::sim {

std::unique_ptr<FlowMethod> makeFlowMethod(const FlowOptions& o) {
  switch (o.method) {
    case FlowMethodKind::Klt: return std::make_unique<KltFlow>(o.klt);
    case FlowMethodKind::Px4Flow:
    case FlowMethodKind::Pmw3901: break;  // a chip of its own (sim::Pmw3901), not a board's flow
  }
  return std::make_unique<Px4Flow>(o.px4flow);
}

const char* flowMethodName(FlowMethodKind method) {
  switch (method) {
    case FlowMethodKind::Klt: return "klt";
    case FlowMethodKind::Pmw3901: return "pmw3901";
    case FlowMethodKind::Px4Flow: break;
  }
  return "px4flow";
}

Px4FlowBoard::Px4FlowBoard(FlowOptions flow, const GyroOptions& gyro, Px4FlowFaults faults)
    : flow_options_(flow),
      faults_(faults),
      flow_(makeFlowMethod(flow)),
      gyro_read_(gyro.range_dps),
      integral_(flow.px4flow.focal_length_mm),
      power_up_us_(-std::llround(faults.boot_time_s * 1e6)) {
  integral_.setGyroTemperature(static_cast<int16_t>(std::lround(gyro.temperature_degc * 100)));
  // A board up before the run has framed all along: count the first span from the run start.
  integral_.setLastFrameTime(clock_us(0));
}

void Px4FlowBoard::settleGyro(const GyroRegisters& at_rest, double frame_rate_hz) {
  gyro_read_.settle(at_rest, std::llround(faults_.boot_time_s * frame_rate_hz));
}

uint32_t Px4FlowBoard::clock_us(int64_t t_us) const {
  return static_cast<uint32_t>(static_cast<uint64_t>(t_us - power_up_us_));
}

bool Px4FlowBoard::up(int64_t t_us) const {
  const double t = t_us * 1e-6;
  return !inWindow(t, faults_.reboot_at_s, faults_.reboot_s);
}

bool Px4FlowBoard::rebootedBy(int64_t t_us) {
  if (rebooted_ || faults_.reboot_at_s < 0 || t_us * 1e-6 < faults_.reboot_at_s + faults_.reboot_s) return false;
  rebooted_ = true;
  // Power-up at the reset: every counter, buffer and the previous image are gone.
  power_up_us_ = std::llround(faults_.reboot_at_s * 1e6);
  integral_.reboot();
  flow_ = makeFlowMethod(flow_options_);
  gyro_read_.reboot();
  last_frame_us_ = t_us;  // nothing to compare the first frame with
  return true;
}

int64_t Px4FlowBoard::gyroReadTime_us(int64_t t_us) const {
  return std::min(t_us, last_frame_us_ + flow_options_.px4flow.gyro_read_after_frame_us);
}

FlowOutput Px4FlowBoard::onFrame(int64_t t_us, const cv::Mat& frame, const GyroRegisters& gyro) {
  const GyroRates rates = gyro_read_.read(gyro);
  const FlowOutput out = flow_->process(frame, rates, static_cast<uint32_t>(t_us - last_frame_us_));
  last_frame_us_ = t_us;
  integral_.onFrame(clock_us(t_us), out, rates);
  return out;
}

}  // namespace tunnelsim::sim
