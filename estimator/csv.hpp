#pragma once
// The host-side readers' CSV pieces (log.csv, truth.csv): cells of a line, and a cell as a
// number with a LogError "where: column 'name': expected a number, got '...'" otherwise.

#include <fmt/format.h>

#include <charconv>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator::csv {

/// The comma-separated cells of a line; a trailing comma ends in an empty cell.
inline std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream stream(line);
  while (std::getline(stream, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// The whole cell as a T (double or an integer type).
template <class T>
T number(const std::string& text, const std::string& where, const std::string& column) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    throw LogError(fmt::format("{}: column '{}': expected a number, got '{}'", where, column, text));
  }
  return value;
}

}  // namespace tunnelsim::estimator::csv
