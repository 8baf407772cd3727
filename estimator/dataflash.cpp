#include "estimator/dataflash.hpp"

#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace tunnelsim::estimator {

namespace {

constexpr uint8_t kHead1 = 0xA3, kHead2 = 0x95, kFmtType = 128;
constexpr size_t kHeader = 3;
// FMT's own layout, which the first message must declare: Type, Length, Name, Format, Columns.
constexpr size_t kFmtLength = kHeader + 1 + 1 + 4 + 16 + 64;
const char* const kFmtFormat = "BBnNZ";

/// What a format character stores (LogStructure.h): its kind and the factor baked into it, or
/// its size alone for text and arrays (no kind).
struct Character {
  size_t size;
  bool numeric;
  PackedField::Kind kind;
  double scale;
};

std::optional<Character> character(char c) {
  using K = PackedField::Kind;
  switch (c) {
    case 'b': return Character{1, true, K::I8, 1};
    case 'B': case 'M': return Character{1, true, K::U8, 1};
    case 'h': return Character{2, true, K::I16, 1};
    case 'H': return Character{2, true, K::U16, 1};
    case 'c': return Character{2, true, K::I16, 1e-2};
    case 'C': return Character{2, true, K::U16, 1e-2};
    case 'g': return Character{2, true, K::F16, 1};
    case 'i': return Character{4, true, K::I32, 1};
    case 'I': return Character{4, true, K::U32, 1};
    case 'e': return Character{4, true, K::I32, 1e-2};
    case 'E': return Character{4, true, K::U32, 1e-2};
    case 'L': return Character{4, true, K::I32, 1e-7};
    case 'f': return Character{4, true, K::F32, 1};
    case 'd': return Character{8, true, K::F64, 1};
    case 'q': return Character{8, true, K::I64, 1};
    case 'Q': return Character{8, true, K::U64, 1};
    case 'n': return Character{4, false, K::U8, 1};
    case 'N': return Character{16, false, K::U8, 1};
    case 'Z': case 'a': return Character{64, false, K::U8, 1};
    default: return std::nullopt;
  }
}

/// A fixed-size text field, up to its first zero.
std::string textField(std::string_view field) {
  return std::string(field.substr(0, field.find('\0')));
}

class Reader {
 public:
  Reader(std::shared_ptr<const std::string> bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {}

  DataFlashFile read() {
    DataFlashFile file;
    file.source = source_;
    file.bytes = bytes_;
    const std::string& b = *bytes_;
    if (!isDataFlash(b)) fail(0, "not a DataFlash log: it does not begin with a message header A3 95 and FMT's type 128");
    size_t pos = 0;
    while (pos < b.size()) {
      if (b.size() - pos < kHeader) fail(pos, fmt::format("truncated: a message header is 3 bytes, {} are left", b.size() - pos));
      if (uint8_t(b[pos]) != kHead1 || uint8_t(b[pos + 1]) != kHead2) {
        fail(pos, fmt::format("expected a message header A3 95, found {:02X} {:02X}", uint8_t(b[pos]), uint8_t(b[pos + 1])));
      }
      const uint8_t type = uint8_t(b[pos + 2]);
      const size_t length = type == kFmtType ? kFmtLength : lengthOf(file, type, pos);
      if (length > b.size() - pos) {
        fail(pos, fmt::format("truncated: a message of type {} is {} bytes, {} are left", type, length, b.size() - pos));
      }
      const std::string_view payload(b.data() + pos + kHeader, length - kHeader);
      if (type == kFmtType) define(file, payload, pos);
      byType_.at(type)->payloads.push_back(payload);
      pos += length;
    }
    describe(file);
    return file;
  }

 private:
  [[noreturn]] void fail(size_t offset, const std::string& what) const {
    throw LogError(fmt::format("{}: offset {}: {}", source_, offset, what));
  }

  size_t lengthOf(const DataFlashFile& file, uint8_t type, size_t at) const {
    const auto f = file.formats.find(type);
    if (f == file.formats.end()) fail(at, fmt::format("a message of type {}, which no FMT defines", type));
    return f->second->length;
  }

  /// An FMT message: the type it defines, checked against its own format characters.
  void define(DataFlashFile& file, std::string_view m, size_t at) {
    auto f = std::make_shared<DataFlashFormat>();
    f->type = uint8_t(m[0]);
    f->length = uint8_t(m[1]);
    f->name = textField(m.substr(2, 4));
    f->format = textField(m.substr(6, 16));
    const std::string columns = textField(m.substr(22, 64));
    if (file.formats.empty() && (f->type != kFmtType || f->format != kFmtFormat || f->length != kFmtLength)) {
      fail(at, fmt::format("the first FMT must define FMT itself (type 128, '{}', {} bytes); it defines type {} '{}', {} bytes",
                           kFmtFormat, kFmtLength, f->type, f->format, f->length));
    }
    std::stringstream names(columns);
    for (std::string c; std::getline(names, c, ',');) f->columns.push_back(c);
    if (f->columns.size() != f->format.size()) {
      fail(at, fmt::format("FMT for '{}': {} format characters '{}' but {} columns '{}'", f->name, f->format.size(), f->format,
                           f->columns.size(), columns));
    }
    size_t size = kHeader;
    for (const char c : f->format) {
      const auto ch = character(c);
      if (!ch) fail(at, fmt::format("FMT for '{}': format character '{}' is not one ArduPilot defines", f->name, c));
      f->offsets.push_back(size - kHeader);
      size += ch->size;
    }
    if (size != f->length) {
      fail(at, fmt::format("FMT for '{}' says {} bytes, its format '{}' makes {}", f->name, f->length, f->format, size));
    }
    if (const auto old = file.formats.find(f->type); old != file.formats.end()) {
      const DataFlashFormat& o = *old->second;
      if (o.name != f->name || o.format != f->format || o.columns != f->columns) {
        fail(at, fmt::format("type {} defined again differently: '{}' '{}', then '{}' '{}'", f->type, o.name, o.format, f->name, f->format));
      }
      return;
    }
    if (file.messages.count(f->name)) fail(at, fmt::format("FMT names '{}' for a second type ({})", f->name, f->type));
    DataFlashMessages& messages = file.messages[f->name];
    messages.format = f;
    byType_[f->type] = &messages;
    file.formats[f->type] = std::move(f);
  }

  /// FMTU, UNIT and MULT, where the log has them: each type's units and its instance column.
  static void describe(DataFlashFile& file) {
    // An id is one character; an entry whose id is not (a log that typed it otherwise) is left out.
    const auto id = [](double v) { return v >= -128 && v <= 127 ? std::optional(char(v)) : std::nullopt; };
    if (const DataFlashMessages* unit = file.find("UNIT"); unit && unit->has("Id") && unit->format->column("Label") >= 0) {
      for (size_t k = 0; k < unit->payloads.size(); ++k) {
        if (const auto c = id(unit->value(k, "Id"))) file.units[*c] = unit->text(k, "Label");
      }
    }
    if (const DataFlashMessages* mult = file.find("MULT"); mult && mult->has("Id") && mult->has("Mult")) {
      for (size_t k = 0; k < mult->payloads.size(); ++k) {
        if (const auto c = id(mult->value(k, "Id"))) file.multipliers[*c] = mult->value(k, "Mult");
      }
    }
    const DataFlashMessages* fmtu = file.find("FMTU");
    if (!fmtu || !fmtu->has("FmtType") || fmtu->format->column("UnitIds") < 0) return;
    for (size_t k = 0; k < fmtu->payloads.size(); ++k) {
      const double type = fmtu->value(k, "FmtType");
      const auto f = type >= 0 && type <= 255 ? file.formats.find(uint8_t(type)) : file.formats.end();
      if (f == file.formats.end()) continue;
      f->second->units = fmtu->text(k, "UnitIds");
      const size_t hash = f->second->units.find('#');
      f->second->instance_column = hash < f->second->columns.size() ? int(hash) : -1;
    }
  }

  std::shared_ptr<const std::string> bytes_;
  std::string source_;
  std::map<uint8_t, DataFlashMessages*> byType_;
};

}  // namespace

int DataFlashFormat::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return int(i);
  }
  return -1;
}

bool DataFlashMessages::has(const std::string& column) const {
  const int i = format->column(column);
  return i >= 0 && character(format->format[size_t(i)])->numeric;
}

PackedField DataFlashMessages::field(const std::string& column) const {
  if (!has(column)) throw LogError(fmt::format("message '{}' has no numeric column '{}'", format->name, column));
  const size_t i = size_t(format->column(column));
  const Character c = *character(format->format[i]);
  return {format->offsets[i], c.kind, c.scale};
}

std::string DataFlashMessages::text(size_t k, const std::string& column) const {
  const int i = format->column(column);
  if (i < 0) throw LogError(fmt::format("message '{}' has no column '{}'", format->name, column));
  return textField(payloads.at(k).substr(format->offsets[size_t(i)], character(format->format[size_t(i)])->size));
}

const DataFlashMessages* DataFlashFile::find(const std::string& name) const {
  const auto m = messages.find(name);
  return m == messages.end() ? nullptr : &m->second;
}

bool isDataFlash(const std::string& head) {
  return head.size() >= kHeader && uint8_t(head[0]) == kHead1 && uint8_t(head[1]) == kHead2 && uint8_t(head[2]) == kFmtType;
}

DataFlashFile readDataFlash(std::string bytes, const std::string& source) {
  return Reader(std::make_shared<const std::string>(std::move(bytes)), source).read();
}

DataFlashFile readDataFlashFile(const std::string& path) { return readDataFlash(readFileBytes(path), path); }

DataFlashWriter::DataFlashWriter(std::ostream& out) : out_(out) {
  lengths_[kFmtType] = kFmtLength;
  format(kFmtType, "FMT", kFmtFormat, "Type,Length,Name,Format,Columns");
}

void DataFlashWriter::format(uint8_t type, const std::string& name, const std::string& format, const std::string& columns) {
  if (name.size() > 4 || format.size() > 16 || columns.size() > 64) {
    throw std::invalid_argument(fmt::format("DataFlash type '{}': FMT holds 4, 16 and 64 characters", name));
  }
  size_t length = kHeader;
  for (const char c : format) {
    const auto ch = character(c);
    if (!ch) throw std::invalid_argument(fmt::format("DataFlash format character '{}'", c));
    length += ch->size;
  }
  if (length > 255) throw std::invalid_argument(fmt::format("DataFlash type '{}': {} bytes, more than FMT's length holds", name, length));
  lengths_[type] = length;
  write(kFmtType, PackedBytes().u8(type).u8(uint8_t(length)).text(name, 4).text(format, 16).text(columns, 64).bytes());
}

void DataFlashWriter::write(uint8_t type, const std::string& payload) {
  const auto length = lengths_.find(type);
  if (length == lengths_.end() || payload.size() + kHeader != length->second) {
    throw std::invalid_argument(fmt::format("DataFlash message of type {}: {} bytes for its format", type, payload.size()));
  }
  out_.put(char(kHead1)).put(char(kHead2)).put(char(type));
  out_ << payload;
}

}  // namespace tunnelsim::estimator
