#include "estimator/estimators.hpp"

#include <fmt/format.h>

namespace tunnelsim::estimator {

namespace {

/// Ends a track: the estimator told no readout follows, and what an external one gave besides
/// the distance kept.
DistanceTrack finished(Estimator& estimator, DistanceTrack track) {
  estimator.finish();
  if (const auto* external = dynamic_cast<const ExternalEstimator*>(&estimator)) {
    track.speed_mps.assign(external->answers().speed_mps.begin(), external->answers().speed_mps.end());
    track.variance_m2.assign(external->answers().variance_m2.begin(), external->answers().variance_m2.end());
  }
  return track;
}

}  // namespace

DistanceTrack runEstimator(Estimator& estimator, const SensorLog& log) {
  DistanceTrack track;
  track.t_us.reserve(log.size());
  track.distance_m.reserve(log.size());
  for (const Readout& r : log) {
    track.t_us.push_back(r.t_us);
    track.distance_m.push_back(estimator.update(r));
  }
  return finished(estimator, std::move(track));
}

const std::vector<std::string>& estimatorNames() {
  static const std::vector<std::string> names = {"standard", "prediction", "hold_last", "imu_prediction", "kalman"};
  return names;
}

std::unique_ptr<Estimator> makeEstimator(const std::string& name, const EstimatorsOptions& options) {
  if (name == "standard") return std::make_unique<StandardEstimator>(options.standard);
  if (name == "prediction") return std::make_unique<PredictionEstimator>(options.prediction);
  if (name == "hold_last") return std::make_unique<HoldLastEstimator>(options.hold_last);
  if (name == "imu_prediction") return std::make_unique<ImuPredictionEstimator>(options.imu_prediction);
  if (name == "kalman") return std::make_unique<KalmanEstimator>(options.kalman);
  if (const auto e = options.external.find(name); e != options.external.end()) return makeExternalEstimator(name, e->second);
  return nullptr;
}

std::vector<std::string> builtInTrackNames() {
  std::vector<std::string> names = {"prediction_read_interval", "prediction_integration_timespan"};
  for (const std::string& name : estimatorNames()) {
    names.insert(names.end(), {name, name + "_raw", name + "_derotated"});
  }
  return names;
}

bool& gyroCompensation(EstimatorsOptions& o, const std::string& name) {
  if (name == "prediction") return o.prediction.measurement.gyro_compensation;
  if (name == "hold_last") return o.hold_last.measurement.gyro_compensation;
  if (name == "imu_prediction") return o.imu_prediction.measurement.gyro_compensation;
  if (name == "kalman") return o.kalman.measurement.gyro_compensation;
  return o.standard.gyro_compensation;
}

std::vector<NamedEstimator> makeEstimators(const EstimatorsOptions& options) {
  std::vector<NamedEstimator> set;
  EstimatorsOptions other_way = options;
  for (const std::string& name : estimatorNames()) {
    set.push_back({name, makeEstimator(name, options)});
    if (options.compare_gyro_compensation) {
      bool& compensated = gyroCompensation(other_way, name);
      compensated = !compensated;
      set.push_back({name + (compensated ? "_derotated" : "_raw"), makeEstimator(name, other_way)});
    }
    if (name == "prediction" && options.compare_velocity_readings) {
      PredictionOptions other = options.prediction;
      const bool read_interval = other.velocity == PredictionVelocity::ReadInterval;
      other.velocity = read_interval ? PredictionVelocity::IntegrationTimespan : PredictionVelocity::ReadInterval;
      set.push_back({read_interval ? "prediction_integration_timespan" : "prediction_read_interval",
                     std::make_unique<PredictionEstimator>(other)});
    }
  }
  for (const auto& [name, external] : options.external) set.push_back({name, makeExternalEstimator(name, external)});
  return set;
}

namespace {

void requireSameReads(const SensorLog& own, const std::vector<SensorLog>& extra) {
  if (extra.size() + 1 > size_t(kMaxFlowSensors)) {
    throw LogError(fmt::format("{} flow sensors' logs: at most {}", extra.size() + 1, kMaxFlowSensors));
  }
  for (size_t s = 0; s < extra.size(); ++s) {
    if (extra[s].size() != own.size()) {
      throw LogError(fmt::format("sensor {}'s log has {} rows, the module's own {}: each read is a row in every log",
                                 s + 1, extra[s].size(), own.size()));
    }
    for (size_t k = 0; k < own.size(); ++k) {
      if (extra[s][k].t_us != own[k].t_us) {
        throw LogError(fmt::format("sensor {}'s row {} is at t_us {}, the module's own at {}: each read is a row in "
                                   "every log", s + 1, k + 1, extra[s][k].t_us, own[k].t_us));
      }
    }
  }
}

}  // namespace

SensorLog mergeByQuality(const SensorLog& own, const std::vector<SensorLog>& extra) {
  requireSameReads(own, extra);
  std::vector<int> last_range(extra.size() + 1, 0);
  std::vector<Real> last_range_m(extra.size() + 1, 0);
  SensorLog merged;
  merged.reserve(own.size());
  for (size_t k = 0; k < own.size(); ++k) {
    size_t best = 0;
    for (size_t s = 0; s <= extra.size(); ++s) {
      const Readout& r = s == 0 ? own[k] : extra[s - 1][k];
      if (r.range_raw_cm > 0) last_range[s] = r.range_raw_cm;
      if (r.range_m > 0) last_range_m[s] = r.range_m;
      const Readout& b = best == 0 ? own[k] : extra[best - 1][k];
      if (r.quality > b.quality) best = s;
    }
    Readout row = best == 0 ? own[k] : extra[best - 1][k];
    row.range_raw_cm = last_range[best];
    row.range_m = last_range_m[best];
    row.imu_samples = own[k].imu_samples;
    row.imu_dv_x_mps = own[k].imu_dv_x_mps, row.imu_dv_y_mps = own[k].imu_dv_y_mps, row.imu_dv_z_mps = own[k].imu_dv_z_mps;
    merged.push_back(row);
  }
  return merged;
}

namespace {

/// A fusing estimator over the sensors' rows, read by read (logs already checked to share their reads).
DistanceTrack fusedTrack(Estimator& estimator, const SensorLog& log, const std::vector<SensorLog>& extra) {
  DistanceTrack track;
  Readout rows[kMaxFlowSensors];
  for (size_t k = 0; k < log.size(); ++k) {
    rows[0] = log[k];
    for (size_t s = 0; s < extra.size(); ++s) rows[s + 1] = extra[s][k];
    track.t_us.push_back(log[k].t_us);
    track.distance_m.push_back(estimator.updateSensors(rows, static_cast<int>(extra.size()) + 1));
  }
  return finished(estimator, std::move(track));
}

}  // namespace

DistanceTrack runEstimator(Estimator& estimator, const SensorLog& log, const std::vector<SensorLog>& extra) {
  if (extra.empty()) return runEstimator(estimator, log);
  if (!estimator.fusesSensors()) return runEstimator(estimator, mergeByQuality(log, extra));
  requireSameReads(log, extra);
  return fusedTrack(estimator, log, extra);
}

std::map<std::string, DistanceTrack> runEstimators(const EstimatorsOptions& options, const SensorLog& log,
                                                   const std::vector<SensorLog>& extra) {
  std::map<std::string, DistanceTrack> tracks;
  if (extra.empty()) {
    for (NamedEstimator& e : makeEstimators(options)) tracks[e.name] = runEstimator(*e.estimator, log);
    return tracks;
  }
  const SensorLog merged = mergeByQuality(log, extra);  // once for every estimator; it checks the reads too
  for (NamedEstimator& e : makeEstimators(options)) {
    tracks[e.name] = e.estimator->fusesSensors() ? fusedTrack(*e.estimator, log, extra) : runEstimator(*e.estimator, merged);
  }
  return tracks;
}

}  // namespace tunnelsim::estimator
