#pragma once
// Readouts written as a PX4 flight logs them: the module's run as a ULog that Flight Review,
// PlotJuggler, pyulog and replay open (run --ulog).

#include <ostream>
#include <string>

#include "estimator/flown_path.hpp"
#include "estimator/measurement.hpp"
#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator {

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

}  // namespace tunnelsim::estimator
