#include "estimator/autopilot_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace tunnelsim::estimator {

namespace {

/// A field of sample k, or `otherwise` when the topic's format lacks it.
double valueOr(const ULogTopic& t, size_t k, const std::string& field, double otherwise) {
  return t.has(field) ? t.value(k, field) : otherwise;
}

/// The flow topic's sample k as a readout: the topic of PX4 1.14 on, or the one before it.
Readout flowReadout(const ULogTopic& flow, size_t k) {
  Readout r;
  r.t_us = static_cast<int64_t>(valueOr(flow, k, "timestamp_sample", flow.value(k, "timestamp")));
  if (flow.name == "sensor_optical_flow") {
    r.pixel_flow_x_integral_rad = flow.value(k, "pixel_flow[0]");
    r.pixel_flow_y_integral_rad = flow.value(k, "pixel_flow[1]");
    if (valueOr(flow, k, "delta_angle_available", 1) != 0) {
      r.gyro_x_rate_integral_rad = valueOr(flow, k, "delta_angle[0]", 0);
      r.gyro_y_rate_integral_rad = valueOr(flow, k, "delta_angle[1]", 0);
      r.gyro_z_rate_integral_rad = valueOr(flow, k, "delta_angle[2]", 0);
    }
    r.integration_timespan_us = static_cast<uint32_t>(flow.value(k, "integration_timespan_us"));
    if (valueOr(flow, k, "distance_available", 0) != 0) r.range_m = valueOr(flow, k, "distance_m", 0);
  } else {
    r.pixel_flow_x_integral_rad = flow.value(k, "pixel_flow_x_integral");
    r.pixel_flow_y_integral_rad = flow.value(k, "pixel_flow_y_integral");
    r.gyro_x_rate_integral_rad = valueOr(flow, k, "gyro_x_rate_integral", 0);
    r.gyro_y_rate_integral_rad = valueOr(flow, k, "gyro_y_rate_integral", 0);
    r.gyro_z_rate_integral_rad = valueOr(flow, k, "gyro_z_rate_integral", 0);
    r.integration_timespan_us = static_cast<uint32_t>(flow.value(k, "integration_timespan"));
    r.frame_count_since_last_readout = static_cast<uint16_t>(valueOr(flow, k, "frame_count_since_last_readout", 0));
    r.gyro_temperature_degc = valueOr(flow, k, "gyro_temperature", 0) / 100.0;
    r.range_m = std::max(0.0, valueOr(flow, k, "ground_distance_m", 0));
  }
  r.quality = static_cast<int>(flow.value(k, "quality"));
  return r;
}

/// distance_sensor's valid ranges in time order: (t_us, metres).
std::vector<std::pair<int64_t, double>> validRanges(const ULogTopic& d) {
  std::vector<std::pair<int64_t, double>> ranges;
  for (size_t k = 0; k < d.samples.size(); ++k) {
    const double r = d.value(k, "current_distance");
    const bool within = r >= valueOr(d, k, "min_distance", 0) && r <= valueOr(d, k, "max_distance", INFINITY);
    if (within && r > 0 && valueOr(d, k, "signal_quality", -1) != 0) ranges.emplace_back(int64_t(d.value(k, "timestamp")), r);
  }
  std::stable_sort(ranges.begin(), ranges.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return ranges;
}

/// Each row gets the latest valid range at or before it (rows in time order).
void matchRanges(SensorLog& log, const std::vector<std::pair<int64_t, double>>& ranges) {
  size_t next = 0;
  double latest = 0;
  for (Readout& r : log) {
    while (next < ranges.size() && ranges[next].first <= r.t_us) latest = ranges[next++].second;
    if (latest > 0) r.range_m = latest;
  }
}

/// The accelerometer's samples summed over each row's interval (the previous row's time, its own].
void matchAccelerometer(SensorLog& log, const ULogTopic& imu) {
  struct Sample {
    int64_t t_us;
    double dv[3];
  };
  std::vector<Sample> samples;
  for (size_t k = 0; k < imu.samples.size(); ++k) {
    const double dt_s = valueOr(imu, k, "accelerometer_integral_dt", 0) * 1e-6;
    const int64_t t = int64_t(imu.value(k, "timestamp")) + int64_t(valueOr(imu, k, "accelerometer_timestamp_relative", 0));
    samples.push_back({t, {imu.value(k, "accelerometer_m_s2[0]") * dt_s, imu.value(k, "accelerometer_m_s2[1]") * dt_s,
                           imu.value(k, "accelerometer_m_s2[2]") * dt_s}});
  }
  std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t_us < b.t_us; });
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

}  // namespace

SensorLog fromULog(const ULogFile& file) {
  const ULogTopic* flow = file.topic("sensor_optical_flow");
  if (!flow) flow = file.topic("optical_flow");
  if (!flow) throw LogError(fmt::format("{}: no flow topic: a ULog needs sensor_optical_flow (PX4 1.14 on) or optical_flow", file.source));
  try {
    SensorLog log;
    for (size_t k = 0; k < flow->samples.size(); ++k) {
      Readout r = flowReadout(*flow, k);
      if (!log.empty() && r.t_us <= log.back().t_us) {
        throw LogError(fmt::format("{} sample {}: timestamp {} is not after the previous {}", flow->name, k + 1, r.t_us, log.back().t_us));
      }
      log.push_back(r);
    }
    if (const ULogTopic* d = file.topic("distance_sensor")) matchRanges(log, validRanges(*d));
    if (const ULogTopic* imu = file.topic("sensor_combined")) matchAccelerometer(log, *imu);
    return log;
  } catch (const LogError& e) {
    throw LogError(fmt::format("{}: {}", file.source, e.what()));
  }
}

std::optional<ReferenceTrack> groundTruthFromULog(const ULogFile& file) {
  const ULogTopic* truth = file.topic("vehicle_local_position_groundtruth");
  if (!truth) return std::nullopt;
  ReferenceTrack track;
  double travelled = 0, x0 = 0, y0 = 0, z0 = 0;
  for (size_t k = 0; k < truth->samples.size(); ++k) {
    const double x = truth->value(k, "x"), y = truth->value(k, "y"), z = truth->value(k, "z");
    if (k > 0) travelled += std::sqrt((x - x0) * (x - x0) + (y - y0) * (y - y0) + (z - z0) * (z - z0));
    x0 = x, y0 = y, z0 = z;
    track.t_us.push_back(int64_t(truth->value(k, "timestamp")));
    track.distance_m.push_back(travelled);
  }
  return track;
}

FlightLog readFlightLogFile(const std::string& path, LogReadOptions options, LogReadReport* report) {
  std::ifstream in(path, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  head.resize(static_cast<size_t>(in.gcount()));
  if (!isULog(head)) return {readLogFile(path, options, report), std::nullopt};
  const ULogFile file = readULogFile(path);
  return {fromULog(file), groundTruthFromULog(file)};
}

}  // namespace tunnelsim::estimator
