#pragma once
// PX4's ULog file format, read and written from its specification (PX4's "ULog File Format"
// page), driven by the definitions each file carries: a topic's fields are found by name in
// the file's own format messages, so that other firmware versions read too. Little endian; a
// file's sizes are checked against the file before anything is allocated.

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "estimator/packed_bytes.hpp"
#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator {

/// One field of a format: a basic type or another format, alone or a fixed-size array.
struct ULogField {
  std::string type;          ///< "float", "uint64_t", ... or a nested format's name
  std::string name;
  int count = 1;             ///< the array's length (1: not an array)
  bool is_array = false;
  size_t offset = 0;         ///< bytes from the sample's start
  size_t element_size = 0;
};

/// A format ('F' message): its fields laid out in order, no alignment.
struct ULogFormat {
  std::string name;
  std::vector<ULogField> fields;
  size_t size = 0;
  /// The field named `name`, or null.
  const ULogField* field(const std::string& name) const;
};

/// One subscribed topic ('A' message) and every sample logged of it ('D' messages).
struct ULogTopic {
  std::string name;
  uint8_t multi_id = 0;
  const ULogFormat* format = nullptr;
  std::vector<std::string> samples;  ///< each sample's bytes, as logged (trailing padding may be cut)
  /// A numeric field of sample k as a double ("x", or "q[2]" for an array's element); throws
  /// LogError naming the topic when the field is not there.
  double value(size_t k, const std::string& field_name) const { return value(k, field(field_name)); }
  /// Whether the topic's format has that numeric field (an array element too).
  bool has(const std::string& field_name) const;
  /// A numeric field resolved once, for reading every sample (throws as value does).
  PackedField field(const std::string& field_name) const;
  /// Sample k's value of a resolved field; throws LogError when the sample ends before it.
  double value(size_t k, const PackedField& field) const;
};

struct ULogFile {
  std::string source;
  uint8_t version = 0;
  uint64_t start_us = 0;
  std::map<std::string, std::shared_ptr<ULogFormat>> formats;
  std::map<std::string, std::string> info;    ///< 'I' messages: key name -> raw value bytes
  std::map<std::string, double> parameters;   ///< 'P' messages (int32_t and float)
  std::vector<ULogTopic> topics;              ///< in subscription order
  std::vector<std::string> logged;            ///< 'L' and 'C' messages' text
  int dropouts = 0;
  /// The topic of that name and instance, or null.
  const ULogTopic* topic(const std::string& name, uint8_t multi_id = 0) const;
};

/// Whether these bytes begin a ULog file (its magic).
bool isULog(const std::string& head);

/// Reads a whole ULog. Throws LogError "source: offset N: what" for a truncated file, a wrong
/// magic, a message whose size disagrees with its format, an unknown format or message id, a
/// format that nests itself, or incompatible flags it does not know.
ULogFile readULog(const std::string& bytes, const std::string& source);
ULogFile readULogFile(const std::string& path);

/// Writes a ULog: the header and flag bits at once, then formats, info and subscriptions
/// (the definitions section), then data. Samples are packed by the caller (PackedBytes).
class ULogWriter {
 public:
  ULogWriter(std::ostream& out, uint64_t start_us);
  /// A format, "name:type field;type field;..." as the format message carries it.
  void format(const std::string& definition);
  /// An information message with a string value ("char[N] key").
  void info(const std::string& key, const std::string& value);
  /// Subscribes a topic; returns its message id.
  uint16_t subscribe(const std::string& name, uint8_t multi_id = 0);
  void data(uint16_t msg_id, const std::string& sample);

 private:
  void message(char type, const std::string& payload);
  std::ostream& out_;
  uint16_t next_id_ = 0;
};

}  // namespace tunnelsim::estimator
