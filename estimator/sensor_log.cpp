#include "estimator/sensor_log.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>

namespace tunnelsim::estimator {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream stream(line);
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double parseNumber(const std::string& text, const std::string& where, const std::string& column) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    throw LogError(fmt::format("{}: column '{}': expected a number, got '{}'", where, column, text));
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
      "range_raw_cm"};
  return columns;
}

void writeLog(std::ostream& out, const SensorLog& log) {
  out << fmt::format("{}\n", fmt::join(logColumns(), ","));
  for (const Readout& r : log) {
    // The integer I2C fields are exact in these decimal formats, so a log round-trips.
    out << fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{},{:.3f},{:.2f},{},{}\n",
                       r.t_us, r.frame_count_since_last_readout, r.pixel_flow_x_integral_rad,
                       r.pixel_flow_y_integral_rad, r.gyro_x_rate_integral_rad,
                       r.gyro_y_rate_integral_rad, r.gyro_z_rate_integral_rad,
                       r.integration_timespan_us, r.sonar_timestamp_us, r.ground_distance_m,
                       r.gyro_temperature_degc, r.quality, r.range_raw_cm);
  }
}

SensorLog readLog(std::istream& in, const std::string& source) {
  std::string line;
  if (!std::getline(in, line)) throw LogError(fmt::format("{}:1: empty log, expected a header", source));
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  for (const std::string& column : logColumns()) {
    if (!index.count(column)) {
      throw LogError(fmt::format("{}:1: header lacks column '{}'", source, column));
    }
  }
  SensorLog log;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    const std::string where = fmt::format("{}:{}", source, line_number);
    if (cells.size() != header.size()) {
      throw LogError(fmt::format("{}: expected {} cells, got {}", where, header.size(), cells.size()));
    }
    auto get = [&](const char* column) { return parseNumber(cells[index[column]], where, column); };
    Readout r;
    r.t_us = static_cast<int64_t>(get("t_us"));
    r.frame_count_since_last_readout = static_cast<uint16_t>(get("frame_count_since_last_readout"));
    r.pixel_flow_x_integral_rad = get("pixel_flow_x_integral_rad");
    r.pixel_flow_y_integral_rad = get("pixel_flow_y_integral_rad");
    r.gyro_x_rate_integral_rad = get("gyro_x_rate_integral_rad");
    r.gyro_y_rate_integral_rad = get("gyro_y_rate_integral_rad");
    r.gyro_z_rate_integral_rad = get("gyro_z_rate_integral_rad");
    r.integration_timespan_us = static_cast<uint32_t>(get("integration_timespan_us"));
    r.sonar_timestamp_us = static_cast<uint32_t>(get("sonar_timestamp_us"));
    r.ground_distance_m = get("ground_distance_m");
    r.gyro_temperature_degc = get("gyro_temperature_degc");
    r.quality = static_cast<int>(get("qual"));
    r.range_raw_cm = static_cast<int>(get("range_raw_cm"));
    if (!log.empty() && r.t_us <= log.back().t_us) {
      throw LogError(fmt::format("{}: t_us must increase (got {} after {})", where, r.t_us,
                                 log.back().t_us));
    }
    log.push_back(r);
  }
  return log;
}

SensorLog readLogFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LogError(fmt::format("{}: cannot open log", path));
  return readLog(in, path);
}

}  // namespace tunnelsim::estimator
