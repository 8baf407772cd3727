#include "sim/module/px4flow_board.hpp"

#include <cmath>

namespace tunnelsim::sim {

std::unique_ptr<FlowMethod> makeFlowMethod(const FlowOptions& o) {
  switch (o.method) {
    case FlowMethodKind::Klt: return std::make_unique<KltFlow>(o.klt);
    case FlowMethodKind::Px4Flow: break;
  }
  return std::make_unique<Px4Flow>(o.px4flow);
}

Px4FlowBoard::Px4FlowBoard(FlowOptions flow, int16_t gyro_temperature_centi_degc, Px4FlowFaults faults)
    : flow_options_(flow),
      faults_(faults),
      flow_(makeFlowMethod(flow)),
      integral_(flow.px4flow.focal_length_mm),
      power_up_us_(-std::llround(faults.boot_time_s * 1e6)) {
  integral_.setGyroTemperature(gyro_temperature_centi_degc);
  // A board up before the run has framed all along: count the first span from the run start.
  integral_.setLastFrameTime(clock_us(0));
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
  last_frame_us_ = t_us;  // nothing to compare the first frame with
  return true;
}

FlowOutput Px4FlowBoard::onFrame(int64_t t_us, const cv::Mat& frame, const GyroRates& gyro) {
  const FlowOutput out = flow_->process(frame, gyro, static_cast<uint32_t>(t_us - last_frame_us_));
  last_frame_us_ = t_us;
  integral_.onFrame(clock_us(t_us), out, gyro);
  return out;
}

}  // namespace tunnelsim::sim
