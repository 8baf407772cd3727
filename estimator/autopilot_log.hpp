#pragma once
// An autopilot's flight log as the estimators' input: PX4's ULog topics and ArduPilot's
// DataFlash messages mapped onto the readouts the module's own log holds
// (docs/autopilot_logs.md lists every field). PX4:
//   flow   sensor_optical_flow (PX4 1.14 on), or optical_flow (before): integrated flow and gyro
//          (rad), integration timespan, quality; one readout per sample, at its timestamp
//   range  distance_sensor: current_distance (m, calibrated) where min <= it <= max and its
//          signal quality is not 0; the latest sample at or before the readout, else the
//          flow topic's own distance. Used as it is (Readout::range_m): no module calibration.
//   accel  sensor_combined: accelerometer_m_s2 × accelerometer_integral_dt summed over each
//          readout's interval, the body frame (FRD) taken as the camera frame of a sensor
//          looking down with its x forward
//   truth  vehicle_local_position_groundtruth, else nothing: its path length over time
// ArduPilot:
//   flow   OF: flowX/flowY and bodyX/bodyY (rad/s) times the interval since the previous OF
//   range  RFND: Dist (m) of the downward rangefinder (Orient 25) with Stat 4 (good) and a
//          quality other than 0; the latest at or before each readout
//   accel  IMU instance 0: AccX..Z (m/s², FRD) times the interval since its previous message

#include <optional>
#include <ostream>
#include <vector>
#include <string>

#include "estimator/dataflash.hpp"
#include "estimator/measurement.hpp"
#include "estimator/score.hpp"
#include "estimator/sensor_log.hpp"
#include "estimator/ulog.hpp"

namespace tunnelsim::estimator {

/// The readouts of a ULog's flow topic; throws LogError naming the file when it has none.
SensorLog fromULog(const ULogFile& file);
/// Ground truth a ULog carries (vehicle_local_position_groundtruth), as a path length.
std::optional<ReferenceTrack> groundTruthFromULog(const ULogFile& file);

/// The readouts of a DataFlash log's OF messages; throws LogError naming the file when it has none.
SensorLog fromDataFlash(const DataFlashFile& file);
/// Ground truth a DataFlash log carries, as a path length: SITL's SIM, else GPS with a 3D fix
/// (Status 3 or more), through its latitude, longitude and altitude sampled at least 0.5 s
/// apart, so that the 1 cm steps of a position in 10⁻⁷ degrees do not add up.
std::optional<ReferenceTrack> groundTruthFromDataFlash(const DataFlashFile& file);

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
/// Writes readouts as PX4 1.14 logs a flow sensor, a rangefinder and an IMU, with the topics,
/// fields and layouts of PX4's message definitions (float32, as PX4 logs them):
///   sensor_optical_flow  one sample a row
///   distance_sensor      the lidar's range calibrated by `calibration`; a row without a return
///                        logs signal_quality 0
///   sensor_combined      the accelerometer's sum over a row's interval as its mean over that
///                        interval (a row without one logs no sample)
///   vehicle_local_position_groundtruth, vehicle_attitude_groundtruth  `truth`, where given
///                        (the position: timestamp, x, y, z and their validity only)
/// fromULog reads it back as the same readouts in float32.
void writePx4ULog(std::ostream& out, const SensorLog& log, const MeasurementOptions& calibration,
                  const FlownPath& truth, const std::string& system_name);

/// The path in a ULog (vehicle_local_position and vehicle_attitude, else their _groundtruth
/// topics) or a DataFlash log (XKF1's PN, PE, PD of core 0 and ATT's Roll, Pitch, Yaw), chosen by
/// content. Throws LogError naming the file when it lacks either, or holds fewer than two of each.
FlownPath readFlownPathFile(const std::string& path);
FlownPath flownPath(const ULogFile& file);
FlownPath flownPath(const DataFlashFile& file);

/// A flight's log and, where the log carries it, its ground truth.
struct FlightLog {
  SensorLog log;
  std::optional<ReferenceTrack> truth;
};
/// A log `replay` takes, chosen by its content, not its name: a ULog (read once, its readouts
/// and its ground truth), a DataFlash log, or else a module's CSV (readLogFile).
FlightLog readFlightLogFile(const std::string& path, LogReadOptions options = {}, LogReadReport* report = nullptr);

}  // namespace tunnelsim::estimator
