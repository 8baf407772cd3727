#include "estimator/ulog.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace tunnelsim::estimator {

namespace {

constexpr char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr size_t kHeaderSize = 16;
constexpr size_t kMaxMessage = 65535;  // a message's size is a uint16_t

const std::map<std::string, size_t>& basicSizes() {
  static const std::map<std::string, size_t> sizes = {
      {"int8_t", 1}, {"uint8_t", 1}, {"int16_t", 2}, {"uint16_t", 2}, {"int32_t", 4}, {"uint32_t", 4},
      {"int64_t", 8}, {"uint64_t", 8}, {"float", 4}, {"double", 8}, {"bool", 1}, {"char", 1}};
  return sizes;
}

template <class T>
T load(const char* p) {
  return loadPacked<T>(p);
}

/// A failure at a file offset.
class Reader {
 public:
  Reader(const std::string& bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}

  [[noreturn]] void fail(size_t offset, const std::string& what) const {
    throw LogError(fmt::format("{}: offset {}: {}", source_, offset, what));
  }

  ULogFile read() {
    ULogFile file;
    file.source = source_;
    const size_t compared = std::min(bytes_.size(), sizeof kMagic);
    if (std::memcmp(bytes_.data(), kMagic, compared) != 0) fail(0, "not a ULog file: its first bytes are not ULog's magic");
    if (bytes_.size() < kHeaderSize) {
      fail(0, fmt::format("truncated: a ULog header is {} bytes, the file has {}", kHeaderSize, bytes_.size()));
    }
    file.version = static_cast<uint8_t>(bytes_[7]);
    file.start_us = load<uint64_t>(bytes_.data() + 8);
    size_t pos = kHeaderSize;
    while (pos < bytes_.size()) {
      if (bytes_.size() - pos < 3) fail(pos, fmt::format("truncated: a message header is 3 bytes, {} are left", bytes_.size() - pos));
      const size_t size = load<uint16_t>(bytes_.data() + pos);
      const char type = bytes_[pos + 2];
      if (size > bytes_.size() - pos - 3) {
        fail(pos, fmt::format("truncated: a '{}' message of {} bytes, {} are left", printable(type), size, bytes_.size() - pos - 3));
      }
      message(file, type, pos, std::string_view(bytes_.data() + pos + 3, size), pos == kHeaderSize);
      pos += 3 + size;
    }
    return file;
  }

 private:
  static char printable(char c) { return c >= 32 && c < 127 ? c : '?'; }

  void need(size_t offset, std::string_view m, size_t n, char type) const {
    if (m.size() < n) fail(offset, fmt::format("a '{}' message of {} bytes, it needs at least {}", type, m.size(), n));
  }

  void message(ULogFile& file, char type, size_t at, std::string_view m, bool first) {
    switch (type) {
      case 'B': return flagBits(at, m, first);
      case 'F': return defineFormat(at, m);
      case 'I': {
        need(at, m, 1, type);
        const size_t key_len = static_cast<uint8_t>(m[0]);
        need(at, m, 1 + key_len, type);
        file.info[keyName(m.substr(1, key_len))] = std::string(m.substr(1 + key_len));
        return;
      }
      case 'M': {
        need(at, m, 2, type);
        const size_t key_len = static_cast<uint8_t>(m[1]);
        need(at, m, 2 + key_len, type);
        file.info[keyName(m.substr(2, key_len))] += std::string(m.substr(2 + key_len));
        return;
      }
      case 'P': return parameter(file, at, m);
      case 'A': return subscribe(file, at, m);
      case 'R': {
        need(at, m, 2, type);
        ids_.erase(load<uint16_t>(m.data()));
        return;
      }
      case 'D': return data(file, at, m);
      case 'L':
        need(at, m, 9, type);
        file.logged.emplace_back(m.substr(9));
        return;
      case 'C':
        need(at, m, 11, type);
        file.logged.emplace_back(m.substr(11));
        return;
      case 'O': ++file.dropouts; return;
      default: return;  // 'S' (sync), 'Q' (default parameters) and types a later version adds: skipped
    }
  }

  void flagBits(size_t at, std::string_view m, bool first) const {
    if (!first) fail(at, "flag bits ('B') must be the first message after the header");
    need(at, m, 40, 'B');
    // incompat_flags[0] bit 0 says data is appended at offsets further on; those are messages
    // like the rest. Any other incompatible flag is a format this reader does not know.
    for (int i = 0; i < 8; ++i) {
      const uint8_t bits = static_cast<uint8_t>(m[8 + i]) & (i == 0 ? 0xFE : 0xFF);
      if (bits) fail(at, fmt::format("incompatible flag bits {:#04x} in byte {}: a ULog this reader does not know", bits, i));
    }
  }

  static std::string keyName(std::string_view key) {
    const size_t space = key.find(' ');
    return std::string(space == std::string_view::npos ? key : key.substr(space + 1));
  }

  void parameter(ULogFile& file, size_t at, std::string_view m) const {
    need(at, m, 1, 'P');
    const size_t key_len = static_cast<uint8_t>(m[0]);
    need(at, m, 1 + key_len + 4, 'P');
    const std::string_view key = m.substr(1, key_len);
    const char* value = m.data() + 1 + key_len;
    file.parameters[keyName(key)] = key.substr(0, 6) == "float " ? double(load<float>(value)) : double(load<int32_t>(value));
  }

  void defineFormat(size_t at, std::string_view m) {
    const size_t colon = m.find(':');
    if (colon == std::string_view::npos || colon == 0) fail(at, "a format ('F') message without 'name:'");
    definitions_[std::string(m.substr(0, colon))] = {std::string(m.substr(colon + 1)), at};
  }

  /// The format of that name, its nested formats laid out first; null when none is defined.
  std::shared_ptr<ULogFormat> resolve(ULogFile& file, const std::string& name, std::set<std::string>& open) {
    if (const auto f = file.formats.find(name); f != file.formats.end()) return f->second;
    const auto d = definitions_.find(name);
    if (d == definitions_.end()) return nullptr;
    const auto& [text, at] = d->second;
    if (!open.insert(name).second) fail(at, fmt::format("format '{}' contains itself", name));
    auto format = std::make_shared<ULogFormat>();
    format->name = name;
    std::stringstream fields(text);
    for (std::string item; std::getline(fields, item, ';');) {
      if (item.empty()) continue;
      const size_t space = item.rfind(' ');
      if (space == std::string::npos) fail(at, fmt::format("format '{}': field '{}' is not 'type name'", name, item));
      ULogField f;
      f.name = item.substr(space + 1);
      f.type = item.substr(0, space);
      if (const size_t bracket = f.type.find('['); bracket != std::string::npos) {
        const size_t close = f.type.find(']', bracket);
        int count = 0;
        for (size_t i = bracket + 1; i < close && close != std::string::npos; ++i) {
          if (f.type[i] < '0' || f.type[i] > '9' || count > int(kMaxMessage)) { count = -1; break; }
          count = count * 10 + (f.type[i] - '0');
        }
        if (close == std::string::npos || count < 1 || count > int(kMaxMessage)) {
          fail(at, fmt::format("format '{}': field '{}' has the array type '{}'", name, f.name, f.type));
        }
        f.count = count, f.is_array = true;
        f.type = f.type.substr(0, bracket);
      }
      if (const auto basic = basicSizes().find(f.type); basic != basicSizes().end()) {
        f.element_size = basic->second;
      } else {
        const auto nested = resolve(file, f.type, open);
        if (!nested) fail(at, fmt::format("format '{}': field '{}' has the type '{}', which no format defines", name, f.name, f.type));
        f.element_size = nested->size;
      }
      f.offset = format->size;
      format->size += f.element_size * size_t(f.count);
      if (format->size > kMaxMessage) fail(at, fmt::format("format '{}' is {} bytes or more: no message can carry it", name, format->size));
      format->fields.push_back(f);
    }
    open.erase(name);
    file.formats[name] = format;
    return format;
  }

  void subscribe(ULogFile& file, size_t at, std::string_view m) {
    need(at, m, 3, 'A');
    ULogTopic topic;
    topic.multi_id = static_cast<uint8_t>(m[0]);
    const uint16_t id = load<uint16_t>(m.data() + 1);
    topic.name = std::string(m.substr(3));
    std::set<std::string> open;
    const auto format = resolve(file, topic.name, open);
    if (!format) fail(at, fmt::format("subscription to '{}', which no format defines", topic.name));
    topic.format = format.get();
    if (ids_.count(id)) fail(at, fmt::format("message id {} subscribed twice", id));
    ids_[id] = file.topics.size();
    file.topics.push_back(topic);
  }

  void data(ULogFile& file, size_t at, std::string_view m) {
    need(at, m, 2, 'D');
    const uint16_t id = load<uint16_t>(m.data());
    const auto t = ids_.find(id);
    if (t == ids_.end()) fail(at, fmt::format("data for message id {}, which no subscription names", id));
    ULogTopic& topic = file.topics[t->second];
    const size_t size = m.size() - 2, full = topic.format->size;
    // A format's trailing _padding fields are not logged, so a sample may end before them.
    size_t shortest = full;
    for (auto f = topic.format->fields.rbegin(); f != topic.format->fields.rend() && f->name.rfind("_padding", 0) == 0; ++f) {
      shortest = f->offset;
    }
    if (size > full || size < shortest) {
      fail(at, fmt::format("a '{}' sample of {} bytes, its format is {}{}", topic.name, size, full,
                           shortest < full ? fmt::format(" ({} without its trailing padding)", shortest) : ""));
    }
    topic.samples.emplace_back(m.substr(2));
  }

  const std::string& bytes_;
  std::string source_;
  std::map<std::string, std::pair<std::string, size_t>> definitions_;  ///< name -> field text, offset
  std::map<uint16_t, size_t> ids_;                                     ///< message id -> topic index
};

/// How a basic type is stored; nullopt for a nested format.
std::optional<PackedField::Kind> basicKind(const std::string& type) {
  using K = PackedField::Kind;
  static const std::map<std::string, K> kinds = {
      {"int8_t", K::I8}, {"uint8_t", K::U8}, {"bool", K::U8}, {"char", K::U8}, {"int16_t", K::I16},
      {"uint16_t", K::U16}, {"int32_t", K::I32}, {"uint32_t", K::U32}, {"int64_t", K::I64}, {"uint64_t", K::U64},
      {"float", K::F32}, {"double", K::F64}};
  const auto k = kinds.find(type);
  return k == kinds.end() ? std::nullopt : std::optional(k->second);
}

/// "q[2]" -> ("q", 2); "x" -> ("x", 0).
std::pair<std::string, int> fieldIndex(const std::string& field) {
  const size_t bracket = field.find('[');
  if (bracket == std::string::npos || field.back() != ']') return {field, 0};
  return {field.substr(0, bracket), std::atoi(field.c_str() + bracket + 1)};
}

}  // namespace

const ULogField* ULogFormat::field(const std::string& name) const {
  for (const ULogField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool ULogTopic::has(const std::string& field_name) const {
  const auto [base, index] = fieldIndex(field_name);
  const ULogField* f = format->field(base);
  return f && index >= 0 && index < f->count && basicKind(f->type);
}

PackedField ULogTopic::field(const std::string& field_name) const {
  if (!has(field_name)) throw LogError(fmt::format("topic '{}' has no numeric field '{}'", name, field_name));
  const auto [base, index] = fieldIndex(field_name);
  const ULogField* f = format->field(base);
  return {f->offset + size_t(index) * f->element_size, *basicKind(f->type)};
}

double ULogTopic::value(size_t k, const PackedField& field) const {
  const std::string& s = samples.at(k);
  if (field.offset + field.size() > s.size()) {
    throw LogError(fmt::format("topic '{}': sample {} ends before byte {}", name, k + 1, field.offset + field.size()));
  }
  return field.read(s.data());
}

const ULogTopic* ULogFile::topic(const std::string& name, uint8_t multi_id) const {
  for (const ULogTopic& t : topics) {
    if (t.name == name && t.multi_id == multi_id) return &t;
  }
  return nullptr;
}

bool isULog(const std::string& head) {
  return head.size() >= sizeof kMagic && std::memcmp(head.data(), kMagic, sizeof kMagic) == 0;
}

ULogFile readULog(const std::string& bytes, const std::string& source) { return Reader(bytes, source).read(); }

ULogFile readULogFile(const std::string& path) { return readULog(readFileBytes(path), path); }

ULogWriter::ULogWriter(std::ostream& out, uint64_t start_us) : out_(out) {
  out_.write(kMagic, sizeof kMagic);
  out_.put(1);  // version
  out_.write(reinterpret_cast<const char*>(&start_us), 8);
  message('B', std::string(40, '\0'));  // no flags, no appended data
}

void ULogWriter::message(char type, const std::string& payload) {
  const auto size = static_cast<uint16_t>(payload.size());
  out_.write(reinterpret_cast<const char*>(&size), 2);
  out_.put(type);
  out_ << payload;
}

void ULogWriter::format(const std::string& definition) { message('F', definition); }

void ULogWriter::info(const std::string& key, const std::string& value) {
  const std::string typed = fmt::format("char[{}] {}", value.size(), key);
  message('I', std::string(1, static_cast<char>(typed.size())) + typed + value);
}

uint16_t ULogWriter::subscribe(const std::string& name, uint8_t multi_id) {
  const uint16_t id = next_id_++;
  std::string payload(1, static_cast<char>(multi_id));
  payload.append(reinterpret_cast<const char*>(&id), 2);
  message('A', payload + name);
  return id;
}

void ULogWriter::data(uint16_t msg_id, const std::string& sample) {
  message('D', std::string(reinterpret_cast<const char*>(&msg_id), 2) + sample);
}

}  // namespace tunnelsim::estimator
