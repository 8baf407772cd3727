// The estimators as flight code, run on a stored log: each readout of log.csv (by column name,
// its fixed-point decimals parsed exactly into the integers the I2C frame carried) goes through
// the five estimators, and every distance is written as the bits of its Real, so two builds can
// be compared bit for bit. No heap, no exceptions, no stdio: io.hpp is the only way out.
//   flight_replay            reads flight_in.csv, writes flight_out.txt (QEMU's working folder)
#include <cstdint>
#include <cstring>

#include "io.hpp"
#include TUNNELSIM_FLIGHT_OPTIONS_HEADER

namespace tunnelsim::flight {
namespace {

using estimator::Readout;
using estimator::Real;

constexpr size_t kMaxLog = 3u << 20;  // a 3 MB log: 25,000 readouts, 40 min at 10 Hz
char log_text[kMaxLog];

/// A decimal with at most `decimals` fraction digits, as the integer value × 10^decimals.
bool parseFixed(const char* s, const char* end, int decimals, int64_t& out) {
  bool negative = false;
  if (s < end && (*s == '-' || *s == '+')) negative = *s++ == '-';
  int64_t value = 0;
  int fraction = -1, digits = 0;
  for (; s < end; ++s) {
    if (*s == '.' && fraction < 0) {
      fraction = 0;
    } else if (*s >= '0' && *s <= '9') {
      if (fraction >= 0 && ++fraction > decimals) return false;
      value = value * 10 + (*s - '0');
      ++digits;
    } else {
      return false;
    }
  }
  for (int k = fraction < 0 ? 0 : fraction; k < decimals; ++k) value *= 10;
  out = negative ? -value : value;
  return digits > 0;
}

enum Column { kT, kFrames, kFlowX, kFlowY, kGyroX, kGyroY, kGyroZ, kTimespan, kQuality, kRange, kImuN, kDvX, kDvY, kDvZ, kColumns };
constexpr const char* kNames[kColumns] = {"t_us", "frame_count_since_last_readout", "pixel_flow_x_integral_rad",
                                          "pixel_flow_y_integral_rad", "gyro_x_rate_integral_rad",
                                          "gyro_y_rate_integral_rad", "gyro_z_rate_integral_rad",
                                          "integration_timespan_us", "qual", "range_raw_cm", "imu_samples",
                                          "imu_dv_x_mps", "imu_dv_y_mps", "imu_dv_z_mps"};
constexpr int kDecimals[kColumns] = {0, 0, 4, 4, 4, 4, 4, 0, 0, 0, 0, 7, 7, 7};

/// The readout of one row; `where[c]` is the index of column c in the row (-1: absent).
bool parseRow(const char* line, const char* end, const int* where, Readout& r) {
  int64_t v[kColumns] = {};
  int index = 0;
  for (const char* cell = line; cell <= end; ++index) {
    const char* stop = cell;
    while (stop < end && *stop != ',') ++stop;
    for (int c = 0; c < kColumns; ++c) {
      if (where[c] == index && !parseFixed(cell, stop, kDecimals[c], v[c])) return false;
    }
    cell = stop + 1;
  }
  r = Readout{};
  r.t_us = v[kT];
  r.frame_count_since_last_readout = static_cast<uint16_t>(v[kFrames]);
  r.pixel_flow_x_integral_rad = Real(v[kFlowX]) / Real(10000);  // the int16 the frame carried
  r.pixel_flow_y_integral_rad = Real(v[kFlowY]) / Real(10000);
  r.gyro_x_rate_integral_rad = Real(v[kGyroX]) / Real(10000);
  r.gyro_y_rate_integral_rad = Real(v[kGyroY]) / Real(10000);
  r.gyro_z_rate_integral_rad = Real(v[kGyroZ]) / Real(10000);
  r.integration_timespan_us = static_cast<uint32_t>(v[kTimespan]);
  r.quality = static_cast<int>(v[kQuality]);
  r.range_raw_cm = static_cast<int>(v[kRange]);
  r.imu_samples = static_cast<int>(v[kImuN]);
  r.imu_dv_x_mps = Real(v[kDvX]) / Real(10000000);
  r.imu_dv_y_mps = Real(v[kDvY]) / Real(10000000);
  r.imu_dv_z_mps = Real(v[kDvZ]) / Real(10000000);
  return true;
}

/// Appends " " and the bits of x in hex.
char* hexBits(char* out, Real x) {
  unsigned char bytes[sizeof(Real)];
  std::memcpy(bytes, &x, sizeof x);
  uint64_t bits = 0;
  for (size_t i = sizeof x; i-- > 0;) bits = (bits << 8) | bytes[i];  // little-endian on both
  *out++ = ' ';
  for (int shift = 8 * sizeof(Real) - 4; shift >= 0; shift -= 4) *out++ = "0123456789abcdef"[(bits >> shift) & 0xF];
  return out;
}

char* decimal(char* out, int64_t v) {
  char digits[24];
  int n = 0;
  const bool negative = v < 0;
  uint64_t u = negative ? uint64_t(0) - uint64_t(v) : uint64_t(v);
  do digits[n++] = char('0' + u % 10); while ((u /= 10) > 0);
  if (negative) *out++ = '-';
  while (n > 0) *out++ = digits[--n];
  return out;
}

int replay() {
  const long size = readFile("flight_in.csv", log_text, kMaxLog);
  if (size <= 0 || static_cast<size_t>(size) == kMaxLog) return 2;
  if (!openOutput("flight_out.txt")) return 3;
  const char* p = log_text;
  const char* const end = log_text + size;
  // The header: where each column the estimators read sits.
  int where[kColumns];
  for (int& w : where) w = -1;
  const char* line_end = static_cast<const char*>(std::memchr(p, '\n', end - p));
  if (!line_end) return 2;
  int index = 0;
  for (const char* cell = p; cell <= line_end; ++index) {
    const char* stop = cell;
    while (stop < line_end && *stop != ',') ++stop;
    for (int c = 0; c < kColumns; ++c) {
      if (std::strlen(kNames[c]) == size_t(stop - cell) && std::memcmp(kNames[c], cell, stop - cell) == 0) where[c] = index;
    }
    cell = stop + 1;
  }
  for (int c = 0; c < kImuN; ++c) if (where[c] < 0) return 2;
  const FlightOptions& o = kFlightOptions;
  estimator::StandardEstimator standard(o.standard);
  estimator::PredictionEstimator prediction(o.prediction);
  estimator::HoldLastEstimator hold_last(o.hold_last);
  estimator::ImuPredictionEstimator imu_prediction(o.imu_prediction);
  estimator::KalmanEstimator kalman(o.kalman);
  estimator::Estimator* const all[] = {&standard, &prediction, &hold_last, &imu_prediction, &kalman};
  for (p = line_end + 1; p < end; p = line_end + 1) {
    line_end = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!line_end) line_end = end;
    if (line_end == p) continue;
    Readout r;
    if (!parseRow(p, line_end, where, r)) return 4;
    char out[256];
    char* q = decimal(out, r.t_us);
    for (estimator::Estimator* e : all) q = hexBits(q, e->update(r));
    *q++ = '\n';
    write(out, q - out);
  }
  return 0;
}

}  // namespace
}  // namespace tunnelsim::flight

int main() { return tunnelsim::flight::replay(); }
