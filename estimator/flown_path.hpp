#pragma once
// The path a vehicle flew, as its autopilot logged it: positions and attitudes over time, read
// from a PX4 ULog or an ArduPilot DataFlash log (docs/autopilot_logs.md), for a scenario's
// recorded trajectory (sim/world/recorded_trajectory) and a run's ULog ground truth.

#include <cstdint>
#include <string>
#include <vector>

#include "estimator/dataflash.hpp"
#include "estimator/ulog.hpp"

namespace tunnelsim::estimator {

/// A vehicle's position in PX4's local frame (m: north, east, down).
struct TimedPosition {
  int64_t t_us = 0;
  double x = 0, y = 0, z = 0;
};
/// A vehicle's attitude: the quaternion (w, x, y, z) rotating its body frame (forward, right,
/// down) into the local frame.
struct TimedAttitude {
  int64_t t_us = 0;
  double q[4] = {1, 0, 0, 0};
};
/// The path a vehicle flew, as its log holds it: each in time order.
struct FlownPath {
  std::vector<TimedPosition> positions;
  std::vector<TimedAttitude> attitudes;
};
/// The path in a ULog (vehicle_local_position and vehicle_attitude, else their _groundtruth
/// topics) or a DataFlash log (XKF1's PN, PE, PD of core 0 and ATT's Roll, Pitch, Yaw), chosen by
/// content. Throws LogError naming the file when it lacks either, or holds fewer than two of each.
FlownPath readFlownPathFile(const std::string& path);
FlownPath flownPath(const ULogFile& file);
FlownPath flownPath(const DataFlashFile& file);

}  // namespace tunnelsim::estimator
