#pragma once
// ArduPilot's DataFlash log (.bin), read from its self-description: every message is
// A3 95 <type> and its fields packed end to end, and FMT messages (type 128, which the first
// message defines for itself) give each type's name, length, format characters and column
// names; FMTU, UNIT and MULT add units and mark the instance column. Columns are found by name
// in the file's own FMTs, so that other firmware versions read too.

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "estimator/packed_bytes.hpp"
#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator {

/// One message type, as its FMT defines it.
struct DataFlashFormat {
  uint8_t type = 0;
  size_t length = 0;                  ///< the whole message, its 3 header bytes included
  std::string name;
  std::string format;                 ///< one character per column (ArduPilot's LogStructure.h)
  std::vector<std::string> columns;
  std::vector<size_t> offsets;        ///< each column's offset in the payload
  std::string units;                  ///< FMTU's unit ids, one per column, where the log has them
  int instance_column = -1;           ///< the column FMTU marks '#', if any
  /// The column's index, or -1.
  int column(const std::string& name) const;
};

/// Every message of one type, in file order.
struct DataFlashMessages {
  std::shared_ptr<const DataFlashFormat> format;
  std::vector<std::string_view> payloads;  ///< each message's fields (into the file's bytes)
  /// Whether the type has a numeric column of that name.
  bool has(const std::string& column) const;
  /// A numeric column resolved once; throws LogError naming the type when it has none.
  PackedField field(const std::string& column) const;
  double value(size_t k, const PackedField& f) const { return f.read(payloads[k].data()); }
  double value(size_t k, const std::string& column) const { return value(k, field(column)); }
  /// A text column (n, N, Z) of message k, its trailing zeros cut.
  std::string text(size_t k, const std::string& column) const;
};

struct DataFlashFile {
  std::string source;
  std::shared_ptr<const std::string> bytes;     ///< the whole file; payloads point into it
  std::map<uint8_t, std::shared_ptr<DataFlashFormat>> formats;  ///< by type id
  std::map<std::string, DataFlashMessages> messages;  ///< by name; types with no message too
  std::map<char, std::string> units;            ///< UNIT: id -> label
  std::map<char, double> multipliers;           ///< MULT: id -> factor
  /// The messages of that name, or null when the log defines no such type.
  const DataFlashMessages* find(const std::string& name) const;
};

/// Whether these bytes begin a DataFlash log: a message header whose type is FMT (128).
bool isDataFlash(const std::string& head);

/// Reads a whole DataFlash log. Throws LogError "source: offset N: what" for a truncated file,
/// a first message that is not FMT defining itself, bytes that are not a message header, a
/// message of a type no FMT defines, an FMT whose length disagrees with its format, or a
/// format character ArduPilot does not define.
DataFlashFile readDataFlash(std::string bytes, const std::string& source);
DataFlashFile readDataFlashFile(const std::string& path);

/// Writes a DataFlash log: FMT's own definition first, then what the caller defines and logs.
class DataFlashWriter {
 public:
  explicit DataFlashWriter(std::ostream& out);
  /// Defines a type: its FMT message, the length taken from the format characters.
  void format(uint8_t type, const std::string& name, const std::string& format, const std::string& columns);
  /// One message of a defined type; throws std::invalid_argument when its size disagrees.
  void write(uint8_t type, const std::string& payload);

 private:
  std::ostream& out_;
  std::map<uint8_t, size_t> lengths_;
};

}  // namespace tunnelsim::estimator
