#pragma once
// Numbers out of an autopilot's log, safely: a field resolved once (or absent from this
// firmware's definitions), times and counts checked before they become integers, the instance
// a message type's messages belong to, and the first bytes that tell a log's format. Shared by
// the readouts (autopilot_log) and the flown path (flown_path).

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "estimator/dataflash.hpp"
#include "estimator/ulog.hpp"

namespace tunnelsim::estimator::log_fields {

/// A logged time (µs since boot) as an integer: LogError for NaN, a negative time or one past
/// 2^62 µs (146,000 years), so that differences of two never overflow.
inline int64_t microseconds(double v, const char* field) {
  if (!(v >= 0 && v <= 4.611686018427388e18)) throw LogError(fmt::format("{} is {}, not a time in microseconds", field, v));
  return static_cast<int64_t>(v);
}

/// A logged count or level as an integer of type T: LogError when T cannot hold it.
template <class T>
T whole(double v, const char* field) {
  if (!(v >= double(std::numeric_limits<T>::lowest()) && v <= double(std::numeric_limits<T>::max()))) {
    throw LogError(fmt::format("{} is {}, outside what a {}-bit integer holds", field, v, 8 * sizeof(T)));
  }
  return static_cast<T>(v);
}

/// A gyro's integral, where PX4 writes NaN for an axis its sensor lacks: 0 then.
inline double angleOrZero(double v) { return std::isfinite(v) ? v : 0.0; }

/// A topic's field resolved once, or absent from this firmware's format.
inline std::optional<PackedField> optional(const ULogTopic& t, const std::string& field) {
  return t.has(field) ? std::optional(t.field(field)) : std::nullopt;
}
inline double valueOr(const ULogTopic& t, size_t k, const std::optional<PackedField>& f, double otherwise) {
  return f ? t.value(k, *f) : otherwise;
}

/// A type's column resolved once, or absent from this firmware's FMT.
inline std::optional<PackedField> optional(const DataFlashMessages& m, const std::string& column) {
  return m.has(column) ? std::optional(m.field(column)) : std::nullopt;
}

/// The messages of one instance: the FMTU's '#' column, else the named one, else every message.
inline std::vector<size_t> instance(const DataFlashMessages& m, int wanted, const std::string& fallback_column) {
  std::optional<PackedField> column;
  if (m.format->instance_column >= 0) column = optional(m, m.format->columns[size_t(m.format->instance_column)]);
  if (!column) column = optional(m, fallback_column);
  std::vector<size_t> picked;
  for (size_t k = 0; k < m.payloads.size(); ++k) {
    if (!column || m.value(k, *column) == wanted) picked.push_back(k);
  }
  return picked;
}

/// A log's content tells its format: ULog's magic, DataFlash's first FMT, else a module CSV.
inline std::string head(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(8, '\0');
  in.read(bytes.data(), 8);
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

}  // namespace tunnelsim::estimator::log_fields
