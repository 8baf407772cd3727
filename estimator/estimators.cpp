#include "estimator/estimators.hpp"

namespace tunnelsim::estimator {

DistanceTrack runEstimator(Estimator& estimator, const SensorLog& log) {
  DistanceTrack track;
  track.t_us.reserve(log.size());
  track.distance_m.reserve(log.size());
  for (const Readout& r : log) {
    track.t_us.push_back(r.t_us);
    track.distance_m.push_back(estimator.update(r));
  }
  return track;
}

std::vector<NamedEstimator> makeEstimators(const EstimatorsOptions& options) {
  std::vector<NamedEstimator> set;
  set.push_back({"standard", std::make_unique<StandardEstimator>(options.standard)});
  set.push_back({"prediction", std::make_unique<PredictionEstimator>(options.prediction)});
  if (options.compare_velocity_readings) {
    PredictionOptions other = options.prediction;
    const bool read_interval = other.velocity == PredictionVelocity::ReadInterval;
    other.velocity = read_interval ? PredictionVelocity::IntegrationTimespan : PredictionVelocity::ReadInterval;
    set.push_back({read_interval ? "prediction_integration_timespan" : "prediction_read_interval",
                   std::make_unique<PredictionEstimator>(other)});
  }
  set.push_back({"hold_last", std::make_unique<HoldLastEstimator>(options.hold_last)});
  set.push_back({"imu_prediction", std::make_unique<ImuPredictionEstimator>(options.imu_prediction)});
  set.push_back({"kalman", std::make_unique<KalmanEstimator>(options.kalman)});
  return set;
}

std::map<std::string, DistanceTrack> runEstimators(const EstimatorsOptions& options, const SensorLog& log) {
  std::map<std::string, DistanceTrack> tracks;
  for (NamedEstimator& e : makeEstimators(options)) tracks[e.name] = runEstimator(*e.estimator, log);
  return tracks;
}

}  // namespace tunnelsim::estimator
