#include "estimator/packed_bytes.hpp"

#include <cmath>

namespace tunnelsim::estimator {

namespace {

/// IEEE 754 half precision, as ArduPilot's 'g' fields hold it.
double halfToDouble(uint16_t h) {
  const int exponent = (h >> 10) & 0x1F, mantissa = h & 0x3FF;
  const double sign = (h & 0x8000) ? -1.0 : 1.0;
  if (exponent == 0) return sign * std::ldexp(mantissa, -24);
  if (exponent == 31) return mantissa ? NAN : sign * INFINITY;
  return sign * std::ldexp(mantissa + 1024, exponent - 25);
}

}  // namespace

size_t PackedField::size() const {
  switch (kind) {
    case Kind::I8: case Kind::U8: return 1;
    case Kind::I16: case Kind::U16: case Kind::F16: return 2;
    case Kind::I32: case Kind::U32: case Kind::F32: return 4;
    default: return 8;
  }
}

double PackedField::read(const char* record) const {
  const char* p = record + offset;
  double v = 0;
  switch (kind) {
    case Kind::I8: v = loadPacked<int8_t>(p); break;
    case Kind::U8: v = loadPacked<uint8_t>(p); break;
    case Kind::I16: v = loadPacked<int16_t>(p); break;
    case Kind::U16: v = loadPacked<uint16_t>(p); break;
    case Kind::I32: v = loadPacked<int32_t>(p); break;
    case Kind::U32: v = loadPacked<uint32_t>(p); break;
    case Kind::I64: v = static_cast<double>(loadPacked<int64_t>(p)); break;
    case Kind::U64: v = static_cast<double>(loadPacked<uint64_t>(p)); break;
    case Kind::F16: v = halfToDouble(loadPacked<uint16_t>(p)); break;
    case Kind::F32: v = loadPacked<float>(p); break;
    case Kind::F64: v = loadPacked<double>(p); break;
  }
  return scale == 1 ? v : v * scale;
}

}  // namespace tunnelsim::estimator
