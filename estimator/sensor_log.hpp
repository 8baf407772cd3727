#pragma once
// The sensor log: one row per I2C readout of the PX4Flow integral frame, plus the latest
// Lidar Lite reading and the accelerometer's velocity increment since the previous row,
// exactly what the real module's logger writes. Estimators read only this.

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/readout.hpp"

namespace tunnelsim::estimator {

using SensorLog = std::vector<Readout>;

/// Thrown for a log that cannot be parsed; the message carries file:line.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The CSV header of a PX4Flow module's log, in column order.
const std::vector<std::string>& logColumns();
/// The header of a log whose flow sensor is a PMW3901: its motion burst's registers in place
/// of the integral frame, then the same range and accelerometer columns.
const std::vector<std::string>& pmw3901LogColumns();
/// Counts per radian the logger divides a PMW3901's motion counts by: PX4's driver's 500.
constexpr double kPmw3901CountsPerRad = 500.0;
/// The readout a PMW3901's burst read at `t_us` gives, `previous_t_us` the read before (-1: none).
/// The burst's counts are the image's motion along the chip's axes, which sit as the PX4Flow's
/// camera does, so its flow fields mean what a PX4Flow's do: x = Δy / 500, y = −Δx / 500 (rad).
/// Quality is SQUAL when the motion bit is set, else 0; the integration timespan is the time
/// since the previous read (the counts ran over all of it); the chip has no gyro (0).
Readout fromMotionBurst(const MotionBurst& burst, int64_t t_us, int64_t previous_t_us, int range_raw_cm);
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
/// One readout as a PX4Flow module's log row (logColumns(), no newline). A PMW3901's row in this
/// form carries its burst as fromMotionBurst reads it.
std::string logRow(const Readout& r);
/// Reads a log by column name (any order, extra columns ignored). Every value must be one the
/// module can write (finite, within its I2C field's integer type, times increasing), else a
/// LogError "source:line: column 'name': expected ..., got ...". `source` names the stream.
SensorLog readLog(std::istream& in, const std::string& source, LogReadOptions options = {},
                  LogReadReport* report = nullptr);
SensorLog readLogFile(const std::string& path, LogReadOptions options = {}, LogReadReport* report = nullptr);
/// A whole file's bytes, as the binary logs' readers take them; LogError "path: cannot read".
std::string readFileBytes(const std::string& path);

}  // namespace tunnelsim::estimator
