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
