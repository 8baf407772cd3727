#include "estimator/sensor_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>

#include "estimator/csv.hpp"

namespace tunnelsim::estimator {
namespace {

/// What the module can write in a column: the I2C field's integer type scaled to SI, or the
/// logger's own clock.
struct ColumnDomain {
  const char* column;
  double min, max;
  bool integer;
};
constexpr double kInt16Rad = 1e-4;  // int16 rad × 10⁴
constexpr ColumnDomain kDomains[] = {
    {"t_us", 0, 9.007199254740992e15, true},  // exact in a double
    {"frame_count_since_last_readout", 0, 65535, true},
    {"pixel_flow_x_integral_rad", -32768 * kInt16Rad, 32767 * kInt16Rad, false},
    {"pixel_flow_y_integral_rad", -32768 * kInt16Rad, 32767 * kInt16Rad, false},
    {"gyro_x_rate_integral_rad", -32768 * kInt16Rad, 32767 * kInt16Rad, false},
    {"gyro_y_rate_integral_rad", -32768 * kInt16Rad, 32767 * kInt16Rad, false},
    {"gyro_z_rate_integral_rad", -32768 * kInt16Rad, 32767 * kInt16Rad, false},
    {"integration_timespan_us", 0, 4294967295.0, true},
    {"sonar_timestamp_us", 0, 4294967295.0, true},
    {"ground_distance_m", 0, 65.535, false},       // uint16 mm
    {"gyro_temperature_degc", -327.68, 327.67, false},  // int16 °C × 100
    {"qual", 0, 255, true},
    {"range_raw_cm", 0, 65535, true},              // Lidar Lite's 16-bit register
};
/// A PMW3901 log's flow columns: the motion burst's registers.
constexpr ColumnDomain kPmwDomains[] = {
    {"t_us", 0, 9.007199254740992e15, true},
    {"pmw_motion", 0, 255, true},
    {"pmw_delta_x", -32768, 32767, true},
    {"pmw_delta_y", -32768, 32767, true},
    {"pmw_squal", 0, 255, true},
    {"pmw_raw_data_sum", 0, 255, true},
    {"pmw_max_raw_data", 0, 255, true},
    {"pmw_min_raw_data", 0, 255, true},
    {"pmw_shutter", 0, 65535, true},
    {"range_raw_cm", 0, 65535, true},
};
/// The optional accelerometer columns: a count and the increments of a ±16 g part summed over
/// at most 65535 samples at 1 kHz (any real module stays far inside).
constexpr ColumnDomain kImuDomains[] = {
    {"imu_samples", 0, 65535, true},
    {"imu_dv_x_mps", -1e4, 1e4, false},
    {"imu_dv_y_mps", -1e4, 1e4, false},
    {"imu_dv_z_mps", -1e4, 1e4, false},
};

/// The cell as a number the column can hold, else a LogError naming what was expected.
double parseCell(const std::string& text, const std::string& where, const ColumnDomain& d) {
  const double value = csv::number<double>(text, where, d.column);
  const bool in_range = std::isfinite(value) && value >= d.min && value <= d.max;
  if (!in_range || (d.integer && value != std::floor(value))) {
    throw LogError(fmt::format("{}: column '{}': expected {} in {} .. {}, got '{}'", where, d.column,
                               d.integer ? "an integer" : "a number", d.min, d.max, text));
  }
  return value;
}

}  // namespace

const std::vector<std::string>& logColumns() {
  static const std::vector<std::string> columns = {
      "t_us",
      "frame_count_since_last_readout",
      "pixel_flow_x_integral_rad",
      "pixel_flow_y_integral_rad",
      "gyro_x_rate_integral_rad",
      "gyro_y_rate_integral_rad",
      "gyro_z_rate_integral_rad",
      "integration_timespan_us",
      "sonar_timestamp_us",
      "ground_distance_m",
      "gyro_temperature_degc",
      "qual",
      "range_raw_cm",
      "imu_samples",
      "imu_dv_x_mps",
      "imu_dv_y_mps",
      "imu_dv_z_mps"};
  return columns;
}

const std::vector<std::string>& pmw3901LogColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const ColumnDomain& d : kPmwDomains) c.push_back(d.column);
    for (const std::string& imu : imuColumns()) c.push_back(imu);
    return c;
  }();
  return columns;
}

Readout fromMotionBurst(const MotionBurst& b, int64_t t_us, int64_t previous_t_us, int range_raw_cm) {
  Readout r;
  r.t_us = t_us;
  r.sensor = FlowSensorKind::Pmw3901;
  r.burst = b;
  r.pixel_flow_x_integral_rad = Real(b.delta_y) / Real(kPmw3901CountsPerRad);
  r.pixel_flow_y_integral_rad = -Real(b.delta_x) / Real(kPmw3901CountsPerRad);
  r.integration_timespan_us = previous_t_us < 0 ? 0 : static_cast<uint32_t>(t_us - previous_t_us);
  r.quality = (b.motion & 0x80) ? b.squal : 0;
  r.range_raw_cm = range_raw_cm;
  return r;
}

double loggedImuDv(double dv_mps) { return std::round(dv_mps * 1e7) / 1e7; }

const std::vector<std::string>& imuColumns() {
  static const std::vector<std::string> columns(logColumns().end() - 4, logColumns().end());
  return columns;
}

namespace {

void writePmw3901Log(std::ostream& out, const SensorLog& log) {
  out << fmt::format("{}\n", fmt::join(pmw3901LogColumns(), ","));
  for (const Readout& r : log) {
    const MotionBurst& b = r.burst;
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.7f},{:.7f},{:.7f}\n", r.t_us, b.motion, b.delta_x,
                       b.delta_y, b.squal, b.raw_data_sum, b.max_raw_data, b.min_raw_data, b.shutter,
                       r.range_raw_cm, r.imu_samples, r.imu_dv_x_mps, r.imu_dv_y_mps, r.imu_dv_z_mps);
  }
}

}  // namespace

std::string logRow(const Readout& r) {
  // The integer I2C fields are exact in these decimal formats, so a log round-trips.
  return fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{:.3f},{:.2f},{},{},{},{:.7f},{:.7f},{:.7f}",
                     r.t_us, r.frame_count_since_last_readout, r.pixel_flow_x_integral_rad,
                     r.pixel_flow_y_integral_rad, r.gyro_x_rate_integral_rad, r.gyro_y_rate_integral_rad,
                     r.gyro_z_rate_integral_rad, r.integration_timespan_us, r.sonar_timestamp_us,
                     r.ground_distance_m, r.gyro_temperature_degc, r.quality, r.range_raw_cm, r.imu_samples,
                     r.imu_dv_x_mps, r.imu_dv_y_mps, r.imu_dv_z_mps);
}

void writeLog(std::ostream& out, const SensorLog& log) {
  if (!log.empty() && log.front().sensor == FlowSensorKind::Pmw3901) return writePmw3901Log(out, log);
  out << fmt::format("{}\n", fmt::join(logColumns(), ","));
  for (const Readout& r : log) out << logRow(r) << '\n';
}

namespace {

void readImu(const std::map<std::string, double>& v, Readout& r) {
  if (!v.count("imu_samples")) return;
  r.imu_samples = static_cast<int>(v.at("imu_samples"));
  r.imu_dv_x_mps = v.at("imu_dv_x_mps");
  r.imu_dv_y_mps = v.at("imu_dv_y_mps");
  r.imu_dv_z_mps = v.at("imu_dv_z_mps");
}

Readout pmw3901Row(const std::map<std::string, double>& v, const Readout* previous) {
  MotionBurst b;
  b.motion = static_cast<uint8_t>(v.at("pmw_motion"));
  b.delta_x = static_cast<int16_t>(v.at("pmw_delta_x"));
  b.delta_y = static_cast<int16_t>(v.at("pmw_delta_y"));
  b.squal = static_cast<uint8_t>(v.at("pmw_squal"));
  b.raw_data_sum = static_cast<uint8_t>(v.at("pmw_raw_data_sum"));
  b.max_raw_data = static_cast<uint8_t>(v.at("pmw_max_raw_data"));
  b.min_raw_data = static_cast<uint8_t>(v.at("pmw_min_raw_data"));
  b.shutter = static_cast<uint16_t>(v.at("pmw_shutter"));
  const int64_t t_us = static_cast<int64_t>(v.at("t_us"));
  Readout r = fromMotionBurst(b, t_us, previous ? previous->t_us : -1, static_cast<int>(v.at("range_raw_cm")));
  readImu(v, r);
  return r;
}

Readout parseRow(const std::vector<std::string>& cells, std::map<std::string, size_t>& index, const std::string& where,
                 const Readout* previous, bool pmw3901) {
  std::map<std::string, double> v;
  if (pmw3901) {
    for (const ColumnDomain& d : kPmwDomains) v[d.column] = parseCell(cells[index[d.column]], where, d);
  } else {
    for (const ColumnDomain& d : kDomains) v[d.column] = parseCell(cells[index[d.column]], where, d);
  }
  if (index.count("imu_samples")) {
    for (const ColumnDomain& d : kImuDomains) v[d.column] = parseCell(cells[index[d.column]], where, d);
  }
  const int64_t t_us = static_cast<int64_t>(v["t_us"]);
  if (previous && t_us <= previous->t_us) {
    throw LogError(fmt::format("{}: column 't_us': must increase (got {} after {})", where, t_us, previous->t_us));
  }
  if (pmw3901) return pmw3901Row(v, previous);
  Readout r;
  r.t_us = static_cast<int64_t>(v["t_us"]);
  r.frame_count_since_last_readout = static_cast<uint16_t>(v["frame_count_since_last_readout"]);
  r.pixel_flow_x_integral_rad = v["pixel_flow_x_integral_rad"];
  r.pixel_flow_y_integral_rad = v["pixel_flow_y_integral_rad"];
  r.gyro_x_rate_integral_rad = v["gyro_x_rate_integral_rad"];
  r.gyro_y_rate_integral_rad = v["gyro_y_rate_integral_rad"];
  r.gyro_z_rate_integral_rad = v["gyro_z_rate_integral_rad"];
  r.integration_timespan_us = static_cast<uint32_t>(v["integration_timespan_us"]);
  r.sonar_timestamp_us = static_cast<uint32_t>(v["sonar_timestamp_us"]);
  r.ground_distance_m = v["ground_distance_m"];
  r.gyro_temperature_degc = v["gyro_temperature_degc"];
  r.quality = static_cast<int>(v["qual"]);
  r.range_raw_cm = static_cast<int>(v["range_raw_cm"]);
  readImu(v, r);
  return r;
}

}  // namespace

SensorLog readLog(std::istream& in, const std::string& source, LogReadOptions options, LogReadReport* report) {
  std::string line;
  if (!std::getline(in, line)) throw LogError(fmt::format("{}:1: empty log, expected a header", source));
  const std::vector<std::string> header = csv::cells(line);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  const std::vector<std::string>& imu = imuColumns();
  const bool has_imu = std::any_of(imu.begin(), imu.end(), [&](const std::string& c) { return index.count(c) > 0; });
  // A PMW3901's log names its burst's registers; anything else is read as a PX4Flow's.
  const bool pmw3901 = index.count("pmw_delta_x") > 0;
  for (const std::string& column : pmw3901 ? pmw3901LogColumns() : logColumns()) {
    const bool optional = !has_imu && std::find(imu.begin(), imu.end(), column) != imu.end();
    if (!index.count(column) && !optional) {
      throw LogError(fmt::format("{}:1: header lacks column '{}'{}", source, column,
                                 std::count(imu.begin(), imu.end(), column)
                                     ? " (the imu_* columns come all together or not at all)"
                                     : ""));
    }
  }
  SensorLog log;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = csv::cells(line);
    const std::string where = fmt::format("{}:{}", source, line_number);
    try {
      if (cells.size() != header.size()) {
        throw LogError(fmt::format("{}: expected {} cells, got {}", where, header.size(), cells.size()));
      }
      log.push_back(parseRow(cells, index, where, log.empty() ? nullptr : &log.back(), pmw3901));
    } catch (const LogError& e) {
      if (!options.skip_bad_rows) throw;
      if (report) {
        if (report->skipped_rows++ == 0) report->first_skipped = e.what();
      }
    }
  }
  return log;
}

SensorLog readLogFile(const std::string& path, LogReadOptions options, LogReadReport* report) {
  std::ifstream in(path);
  if (!in) throw LogError(fmt::format("{}: cannot open log", path));
  return readLog(in, path, options, report);
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogError(fmt::format("{}: cannot read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tunnelsim::estimator
