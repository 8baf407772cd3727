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
#include <string>

#include "estimator/dataflash.hpp"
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

/// A flight's log and, where the log carries it, its ground truth.
struct FlightLog {
  SensorLog log;
  std::optional<ReferenceTrack> truth;
};
/// A log `replay` takes, chosen by its content, not its name: a ULog (read once, its readouts
/// and its ground truth), a DataFlash log, or else a module's CSV (readLogFile).
FlightLog readFlightLogFile(const std::string& path, LogReadOptions options = {}, LogReadReport* report = nullptr);

}  // namespace tunnelsim::estimator
