#pragma once
// The sensor log: one row per I2C readout of the PX4Flow integral frame, plus the latest
// Lidar Lite reading and the accelerometer's velocity increment since the previous row,
// exactly what the real module's logger writes. Estimators read only this.

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace tunnelsim::estimator {

/// One readout of `i2c_integral_frame`, converted from its integer fields to SI units.
struct Readout {
  int64_t t_us = 0;                         ///< logger time of the read
  uint16_t frame_count_since_last_readout = 0;
  double pixel_flow_x_integral_rad = 0;     ///< int16 rad*10000 / 10000
  double pixel_flow_y_integral_rad = 0;
  double gyro_x_rate_integral_rad = 0;
  double gyro_y_rate_integral_rad = 0;
  double gyro_z_rate_integral_rad = 0;
  uint32_t integration_timespan_us = 0;     ///< time covered by valid frames only
  uint32_t sonar_timestamp_us = 0;
  double ground_distance_m = 0;             ///< PX4Flow's own sonar (none on this module: 0)
  double gyro_temperature_degc = 0;
  int quality = 0;                          ///< 0..255, mean over valid frames
  int range_raw_cm = 0;                     ///< Lidar Lite raw reading, 0 = no return
  /// The Teensy's accelerometer: samples summed since the previous row (0: none, or a log
  /// written without the imu_* columns), and their sum × sample period, i.e. the velocity
  /// increment Σ f·Δt of the specific force f in the camera frame (m/s; gravity included).
  int imu_samples = 0;
  double imu_dv_x_mps = 0, imu_dv_y_mps = 0, imu_dv_z_mps = 0;
};

using SensorLog = std::vector<Readout>;

/// Thrown for a log that cannot be parsed; the message carries file:line.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The CSV header, in column order.
const std::vector<std::string>& logColumns();
/// The accelerometer's columns: a log has all of them or none (a module without one).
const std::vector<std::string>& imuColumns();
/// A velocity increment as the logger writes it, with 7 decimals (m/s): k / 10⁷ is the double
/// nearest the decimal it prints, so a log read back holds the very value the run scored.
double loggedImuDv(double dv_mps);

struct LogReadOptions {
  bool skip_bad_rows = false;  ///< drop a row the module could not have written, instead of failing
};
struct LogReadReport {
  int skipped_rows = 0;
  std::string first_skipped;   ///< the first skipped row's error
};

void writeLog(std::ostream& out, const SensorLog& log);
/// Reads a log by column name (any order, extra columns ignored). Every value must be one the
/// module can write (finite, within its I2C field's integer type, times increasing), else a
/// LogError "source:line: column 'name': expected ..., got ...". `source` names the stream.
SensorLog readLog(std::istream& in, const std::string& source, LogReadOptions options = {},
                  LogReadReport* report = nullptr);
SensorLog readLogFile(const std::string& path, LogReadOptions options = {}, LogReadReport* report = nullptr);

}  // namespace tunnelsim::estimator
