#include "estimator/autopilot_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>

#include "estimator/log_fields.hpp"

namespace tunnelsim::estimator {

using log_fields::angleOrZero;
using log_fields::head;
using log_fields::instance;
using log_fields::microseconds;
using log_fields::optional;
using log_fields::valueOr;
using log_fields::whole;

namespace {

/// A range reading an autopilot logged as valid: its time and metres.
struct Range {
  int64_t t_us;
  double m;
};

/// An accelerometer sample: its time and its velocity increment (m/s, body frame).
struct Increment {
  int64_t t_us;
  double dv[3];
};

/// Each row gets the latest valid range at or before it (rows in time order).
void matchRanges(SensorLog& log, std::vector<Range> ranges) {
  std::stable_sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) { return a.t_us < b.t_us; });
  size_t next = 0;
  double latest = 0;
  for (Readout& r : log) {
    while (next < ranges.size() && ranges[next].t_us <= r.t_us) latest = ranges[next++].m;
    if (latest > 0) r.range_m = latest;
  }
}

/// The accelerometer's increments summed over each row's interval (the previous row's time, its own].
void matchAccelerometer(SensorLog& log, std::vector<Increment> samples) {
  std::stable_sort(samples.begin(), samples.end(), [](const Increment& a, const Increment& b) { return a.t_us < b.t_us; });
  size_t next = 0;
  for (size_t i = 0; i < log.size(); ++i) {
    Readout& r = log[i];
    while (next < samples.size() && samples[next].t_us <= r.t_us) {
      if (i > 0 && samples[next].t_us > log[i - 1].t_us) {
        ++r.imu_samples;
        r.imu_dv_x_mps += samples[next].dv[0], r.imu_dv_y_mps += samples[next].dv[1], r.imu_dv_z_mps += samples[next].dv[2];
      }
      ++next;
    }
  }
}

/// A flow integral: LogError when it is not a number.
double finiteFlow(double v, const char* field) {
  if (!std::isfinite(v)) throw LogError(fmt::format("{} is {}, not a flow angle", field, v));
  return v;
}

/// Rows must come in time order: the estimators integrate over the intervals between them.
void append(SensorLog& log, const Readout& r, const std::string& what, size_t k) {
  if (!log.empty() && r.t_us <= log.back().t_us) {
    throw LogError(fmt::format("{} {}: timestamp {} is not after the previous {}", what, k + 1, r.t_us, log.back().t_us));
  }
  log.push_back(r);
}

// ---- PX4 ULog ----

/// The flow topic's fields, resolved once: PX4 1.14 on (sensor_optical_flow) or before (optical_flow).
struct FlowFields {
  explicit FlowFields(const ULogTopic& t) : current(t.name == "sensor_optical_flow") {
    time = current && t.has("timestamp_sample") ? t.field("timestamp_sample") : t.field("timestamp");
    quality = t.field("quality");
    if (current) {
      flow = {t.field("pixel_flow[0]"), t.field("pixel_flow[1]")};
      gyro = {optional(t, "delta_angle[0]"), optional(t, "delta_angle[1]"), optional(t, "delta_angle[2]")};
      gyro_available = optional(t, "delta_angle_available");
      timespan = t.field("integration_timespan_us");
      range = optional(t, "distance_m"), range_available = optional(t, "distance_available");
    } else {
      flow = {t.field("pixel_flow_x_integral"), t.field("pixel_flow_y_integral")};
      gyro = {optional(t, "gyro_x_rate_integral"), optional(t, "gyro_y_rate_integral"), optional(t, "gyro_z_rate_integral")};
      timespan = t.field("integration_timespan");
      frames = optional(t, "frame_count_since_last_readout"), temperature = optional(t, "gyro_temperature");
      range = optional(t, "ground_distance_m");
    }
  }

  Readout readout(const ULogTopic& t, size_t k) const {
    Readout r;
    r.t_us = microseconds(t.value(k, time), "the flow's timestamp");
    r.pixel_flow_x_integral_rad = finiteFlow(t.value(k, flow[0]), "the flow's x integral");
    r.pixel_flow_y_integral_rad = finiteFlow(t.value(k, flow[1]), "the flow's y integral");
    if (valueOr(t, k, gyro_available, 1) != 0) {
      r.gyro_x_rate_integral_rad = angleOrZero(valueOr(t, k, gyro[0], 0));
      r.gyro_y_rate_integral_rad = angleOrZero(valueOr(t, k, gyro[1], 0));
      r.gyro_z_rate_integral_rad = angleOrZero(valueOr(t, k, gyro[2], 0));
    }
    r.integration_timespan_us = whole<uint32_t>(t.value(k, timespan), "the integration timespan");
    r.frame_count_since_last_readout = whole<uint16_t>(valueOr(t, k, frames, 0), "the frame count");
    r.gyro_temperature_degc = valueOr(t, k, temperature, 0) / 100.0;
    // PX4 1.14 on says whether its distance is there; the older topic's is negative when unknown.
    if (valueOr(t, k, range_available, current ? 0 : 1) != 0) r.range_m = std::max(0.0, valueOr(t, k, range, 0));
    r.quality = whole<uint8_t>(t.value(k, quality), "the flow's quality");
    return r;
  }

  bool current;
  PackedField time, quality, timespan;
  std::array<PackedField, 2> flow;
  std::array<std::optional<PackedField>, 3> gyro;
  std::optional<PackedField> gyro_available, range, range_available, frames, temperature;
};

/// distance_sensor's valid readings: within its min and max, and of a quality other than 0.
std::vector<Range> validRanges(const ULogTopic& d) {
  const PackedField time = d.field("timestamp"), distance = d.field("current_distance");
  const auto low = optional(d, "min_distance"), high = optional(d, "max_distance"), quality = optional(d, "signal_quality");
  std::vector<Range> ranges;
  for (size_t k = 0; k < d.samples.size(); ++k) {
    const double r = d.value(k, distance);
    const bool within = r >= valueOr(d, k, low, 0) && r <= valueOr(d, k, high, INFINITY);
    if (within && r > 0 && valueOr(d, k, quality, -1) != 0) ranges.push_back({microseconds(d.value(k, time), "distance_sensor's timestamp"), r});
  }
  return ranges;
}

/// sensor_combined's accelerometer: m/s² over its integration time, at its own timestamp.
std::vector<Increment> increments(const ULogTopic& imu) {
  const PackedField time = imu.field("timestamp");
  const auto relative = optional(imu, "accelerometer_timestamp_relative"), dt = optional(imu, "accelerometer_integral_dt");
  const PackedField a[3] = {imu.field("accelerometer_m_s2[0]"), imu.field("accelerometer_m_s2[1]"), imu.field("accelerometer_m_s2[2]")};
  std::vector<Increment> samples;
  for (size_t k = 0; k < imu.samples.size(); ++k) {
    const double dt_s = valueOr(imu, k, dt, 0) * 1e-6;
    const int64_t t = microseconds(imu.value(k, time), "sensor_combined's timestamp") +
                      whole<int32_t>(valueOr(imu, k, relative, 0), "accelerometer_timestamp_relative");
    if (!std::isfinite(dt_s)) continue;
    samples.push_back({t, {imu.value(k, a[0]) * dt_s, imu.value(k, a[1]) * dt_s, imu.value(k, a[2]) * dt_s}});
  }
  return samples;
}

// ---- ArduPilot DataFlash ----

/// OF's rates (rad/s) integrated over the interval since the previous OF message; the first
/// message takes the interval to the next. ArduPilot divides the PX4Flow's integrals by its
/// integration time and logs no time, so the interval stands in for it.
SensorLog flowReadouts(const DataFlashMessages& of) {
  const PackedField time = of.field("TimeUS"), quality = of.field("Qual"), fx = of.field("flowX"), fy = of.field("flowY");
  const auto bx = optional(of, "bodyX"), by = optional(of, "bodyY");
  const size_t n = of.payloads.size();
  std::vector<int64_t> t_us(n);
  for (size_t k = 0; k < n; ++k) t_us[k] = microseconds(of.value(k, time), "OF's TimeUS");
  SensorLog log;
  for (size_t k = 0; k < n; ++k) {
    Readout r;
    r.t_us = t_us[k];
    const int64_t dt_us = k > 0 ? t_us[k] - t_us[k - 1] : n > 1 ? t_us[1] - t_us[0] : 0;
    const double dt_s = std::max<int64_t>(dt_us, 0) * 1e-6;
    r.integration_timespan_us = uint32_t(std::clamp<int64_t>(dt_us, 0, UINT32_MAX));
    r.pixel_flow_x_integral_rad = finiteFlow(of.value(k, fx), "OF's flowX") * dt_s;
    r.pixel_flow_y_integral_rad = finiteFlow(of.value(k, fy), "OF's flowY") * dt_s;
    if (bx) r.gyro_x_rate_integral_rad = angleOrZero(of.value(k, *bx)) * dt_s;
    if (by) r.gyro_y_rate_integral_rad = angleOrZero(of.value(k, *by)) * dt_s;
    r.quality = whole<uint8_t>(of.value(k, quality), "OF's Qual");
    append(log, r, "OF message", k);
  }
  return log;
}

/// RFND's good readings (Stat 4) of the downward rangefinder (Orient 25), else of instance 0.
std::vector<Range> validRanges(const DataFlashMessages& rfnd) {
  constexpr int kGood = 4, kDownward = 25;  // RangeFinder::Status::Good, ROTATION_PITCH_270
  const PackedField time = rfnd.field("TimeUS"), distance = rfnd.field("Dist");
  const auto status = optional(rfnd, "Stat"), orientation = optional(rfnd, "Orient"), quality = optional(rfnd, "Quality");
  std::vector<size_t> picked;
  if (orientation) {
    for (size_t k = 0; k < rfnd.payloads.size(); ++k) {
      if (rfnd.value(k, *orientation) == kDownward) picked.push_back(k);
    }
  }
  if (picked.empty()) picked = instance(rfnd, 0, "Instance");
  std::vector<Range> ranges;
  for (const size_t k : picked) {
    const double m = rfnd.value(k, distance);
    const bool good = (!status || rfnd.value(k, *status) == kGood) && (!quality || rfnd.value(k, *quality) != 0);
    if (good && m > 0 && std::isfinite(m)) ranges.push_back({microseconds(rfnd.value(k, time), "RFND's TimeUS"), m});
  }
  return ranges;
}

/// IMU instance 0's accelerometer (m/s²) times the interval since its previous message.
std::vector<Increment> increments(const DataFlashMessages& imu) {
  const PackedField time = imu.field("TimeUS");
  const PackedField a[3] = {imu.field("AccX"), imu.field("AccY"), imu.field("AccZ")};
  std::vector<Increment> samples;
  const std::vector<size_t> picked = instance(imu, 0, "I");
  for (size_t i = 1; i < picked.size(); ++i) {
    const size_t k = picked[i];
    const int64_t t = microseconds(imu.value(k, time), "IMU's TimeUS");
    const double dt_s = double(t - microseconds(imu.value(picked[i - 1], time), "IMU's TimeUS")) * 1e-6;
    samples.push_back({t, {imu.value(k, a[0]) * dt_s, imu.value(k, a[1]) * dt_s, imu.value(k, a[2]) * dt_s}});
  }
  return samples;
}

/// A path length through geodetic positions (degrees, metres up), on the WGS-84 ellipsoid's
/// local radii of curvature, a step at least `min_step_us` long (and the last).
ReferenceTrack geodeticPathLength(const std::vector<std::array<double, 4>>& fixes, int64_t min_step_us) {
  constexpr double a = 6378137.0, e2 = 6.69437999014e-3, kRad = M_PI / 180;
  const auto step = [&](const std::array<double, 4>& p, const std::array<double, 4>& q) {
    const double lat = 0.5 * (p[1] + q[1]) * kRad, s2 = std::sin(lat) * std::sin(lat);
    const double north = (q[1] - p[1]) * kRad * a * (1 - e2) / std::pow(1 - e2 * s2, 1.5);
    const double east = (q[2] - p[2]) * kRad * a / std::sqrt(1 - e2 * s2) * std::cos(lat);
    return std::sqrt(north * north + east * east + (q[3] - p[3]) * (q[3] - p[3]));
  };
  ReferenceTrack track{{int64_t(fixes[0][0])}, {0.0}};
  size_t from = 0;
  for (size_t k = 1; k < fixes.size(); ++k) {
    if (fixes[k][0] - fixes[from][0] < min_step_us && k + 1 < fixes.size()) continue;
    track.t_us.push_back(int64_t(fixes[k][0]));
    track.distance_m.push_back(track.distance_m.back() + step(fixes[from], fixes[k]));
    from = k;
  }
  return track;
}

}  // namespace

SensorLog fromULog(const ULogFile& file) {
  const ULogTopic* flow = file.topic("sensor_optical_flow");
  if (!flow) flow = file.topic("optical_flow");
  if (!flow) throw LogError(fmt::format("{}: no flow topic: a ULog needs sensor_optical_flow (PX4 1.14 on) or optical_flow", file.source));
  try {
    const FlowFields fields(*flow);
    SensorLog log;
    for (size_t k = 0; k < flow->samples.size(); ++k) append(log, fields.readout(*flow, k), flow->name + " sample", k);
    if (const ULogTopic* d = file.topic("distance_sensor")) matchRanges(log, validRanges(*d));
    if (const ULogTopic* imu = file.topic("sensor_combined")) matchAccelerometer(log, increments(*imu));
    return log;
  } catch (const LogError& e) {
    throw LogError(fmt::format("{}: {}", file.source, e.what()));
  }
}

std::optional<ReferenceTrack> groundTruthFromULog(const ULogFile& file) {
  const ULogTopic* truth = file.topic("vehicle_local_position_groundtruth");
  if (!truth) return std::nullopt;
  const PackedField time = truth->field("timestamp"), x = truth->field("x"), y = truth->field("y"), z = truth->field("z");
  ReferenceTrack track;
  double travelled = 0, x0 = 0, y0 = 0, z0 = 0;
  for (size_t k = 0; k < truth->samples.size(); ++k) {
    const double xk = truth->value(k, x), yk = truth->value(k, y), zk = truth->value(k, z);
    if (k > 0) travelled += std::sqrt((xk - x0) * (xk - x0) + (yk - y0) * (yk - y0) + (zk - z0) * (zk - z0));
    x0 = xk, y0 = yk, z0 = zk;
    track.t_us.push_back(microseconds(truth->value(k, time), "the ground truth's timestamp"));
    track.distance_m.push_back(travelled);
  }
  return track;
}

SensorLog fromDataFlash(const DataFlashFile& file) {
  const DataFlashMessages* of = file.find("OF");
  if (!of || of->payloads.empty()) throw LogError(fmt::format("{}: no flow messages: a DataFlash log needs OF", file.source));
  try {
    SensorLog log = flowReadouts(*of);
    if (const DataFlashMessages* rfnd = file.find("RFND")) matchRanges(log, validRanges(*rfnd));
    if (const DataFlashMessages* imu = file.find("IMU")) matchAccelerometer(log, increments(*imu));
    return log;
  } catch (const LogError& e) {
    throw LogError(fmt::format("{}: {}", file.source, e.what()));
  }
}

std::optional<ReferenceTrack> groundTruthFromDataFlash(const DataFlashFile& file) {
  const DataFlashMessages* sim = file.find("SIM");
  const DataFlashMessages* gps = file.find("GPS");
  const DataFlashMessages* m = sim && !sim->payloads.empty() ? sim : gps;
  if (!m || m->payloads.empty() || !m->has("Lat") || !m->has("Lng") || !m->has("Alt")) return std::nullopt;
  const PackedField t = m->field("TimeUS"), lat = m->field("Lat"), lng = m->field("Lng"), alt = m->field("Alt");
  const auto status = m == gps ? optional(*m, "Status") : std::nullopt;
  std::vector<std::array<double, 4>> fixes;
  for (const size_t k : m == gps ? instance(*m, 0, "I") : instance(*m, 0, "")) {
    if (status && m->value(k, *status) < 3) continue;  // no 3D fix
    const std::array<double, 4> fix = {double(microseconds(m->value(k, t), "TimeUS")), m->value(k, lat), m->value(k, lng), m->value(k, alt)};
    if (!std::isfinite(fix[1] + fix[2] + fix[3])) continue;
    if (!fixes.empty() && fix[0] <= fixes.back()[0]) throw LogError(fmt::format("{}: {} message {}: time not after the previous", file.source, m->format->name, k + 1));
    fixes.push_back(fix);
  }
  if (fixes.size() < 2) return std::nullopt;
  constexpr int64_t kMinStep_us = 500000;
  return geodeticPathLength(fixes, kMinStep_us);
}

FlightLog readFlightLogFile(const std::string& path, LogReadOptions options, LogReadReport* report) {
  const std::string start = head(path);
  if (isULog(start)) {
    const ULogFile file = readULogFile(path);
    return {fromULog(file), groundTruthFromULog(file)};
  }
  if (isDataFlash(start)) {
    const DataFlashFile file = readDataFlashFile(path);
    return {fromDataFlash(file), groundTruthFromDataFlash(file)};
  }
  return {readLogFile(path, options, report), std::nullopt};
}

}  // namespace tunnelsim::estimator
