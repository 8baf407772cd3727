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
  return nullptr;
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
  return set;
}

std::map<std::string, DistanceTrack> runEstimators(const EstimatorsOptions& options, const SensorLog& log) {
  std::map<std::string, DistanceTrack> tracks;
  for (NamedEstimator& e : makeEstimators(options)) tracks[e.name] = runEstimator(*e.estimator, log);
  return tracks;
}

}  // namespace tunnelsim::estimator
