#pragma once
// Little-endian fields packed end to end, as both autopilots' binary logs hold them (ULog,
// DataFlash): read from a byte offset, or appended to a message being written. The hosts we
// build for are little endian, as the formats are.

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <string>

namespace tunnelsim::estimator {

/// The value of type T at p (no alignment needed).
template <class T>
T loadPacked(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// A numeric field of a binary log's records, resolved once from the log's own definitions:
/// where it sits in a record, how it is stored and the factor its format bakes in.
struct PackedField {
  enum class Kind : uint8_t { I8, U8, I16, U16, I32, U32, I64, U64, F16, F32, F64 };
  size_t offset = 0;
  Kind kind = Kind::U8;
  double scale = 1;
  /// Bytes the field takes.
  size_t size() const;
  /// The field's value in the record starting at `record`.
  double read(const char* record) const;
};

/// One message's fields, appended in order.
class PackedBytes {
 public:
  PackedBytes& u8(uint8_t v) { return raw(&v, 1); }
  PackedBytes& i8(int8_t v) { return raw(&v, 1); }
  PackedBytes& u16(uint16_t v) { return raw(&v, 2); }
  PackedBytes& i16(int16_t v) { return raw(&v, 2); }
  PackedBytes& u32(uint32_t v) { return raw(&v, 4); }
  PackedBytes& i32(int32_t v) { return raw(&v, 4); }
  PackedBytes& u64(uint64_t v) { return raw(&v, 8); }
  PackedBytes& i64(int64_t v) { return raw(&v, 8); }
  PackedBytes& f32(float v) { return raw(&v, 4); }
  PackedBytes& f64(double v) { return raw(&v, 8); }
  PackedBytes& pad(size_t n) { bytes_.append(n, '\0'); return *this; }
  /// A fixed-size text field (char[n]), cut or padded with zeros.
  PackedBytes& text(const std::string& s, size_t n) {
    bytes_.append(s.substr(0, n));
    return pad(n - std::min(n, s.size()));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  PackedBytes& raw(const void* v, size_t n) {
    bytes_.append(static_cast<const char*>(v), n);
    return *this;
  }
  std::string bytes_;
};

}  // namespace tunnelsim::estimator
