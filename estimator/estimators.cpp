#include "estimator/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tunnelsim::estimator {

double Measurement::angleRad(const Readout& r) const {
  double x = r.pixel_flow_x_integral_rad;
  double y = r.pixel_flow_y_integral_rad;
  if (options_.gyro_compensation) {
    // A pure rotation makes each flow integral equal the gyro integral about the same axis.
    x -= r.gyro_x_rate_integral_rad;
    y -= r.gyro_y_rate_integral_rad;
  }
  switch (options_.axis) {
    case FlowAxis::X: return std::abs(x);
    case FlowAxis::Y: return std::abs(y);
    case FlowAxis::Norm: break;
  }
  return std::hypot(x, y);
}

double Measurement::updateRange(const Readout& r) {
  // 0 is the Lidar Lite's "no return"; a raw value the calibration maps to no range at all
  // (below 93 cm raw) can only be a fault. Either way the last good range stands.
  const double range_m = (options_.range_scale * r.range_raw_cm + options_.range_offset_cm) / 100.0;
  if (r.range_raw_cm > 0 && range_m > 0) range_m_ = range_m;
  return range_m_;
}

double StandardEstimator::update(const Readout& r) {
  const double range_m = measure_.updateRange(r);
  distance_m_ += measure_.angleRad(r) * range_m;
  return distance_m_;
}

PredictionEstimator::PredictionEstimator(PredictionOptions options)
    : options_(options), measure_(options.measurement) {}

double PredictionEstimator::predict(double t_p) const {
  if (history_.empty()) return 0.0;
  const Sample& newest = history_.back();
  double v = 0.0;
  if (options_.combine == PredictionCombine::LeastSquares && history_.size() >= 2) {
    double mean_t = 0, mean_v = 0;
    for (const Sample& s : history_) mean_t += s.t_s, mean_v += s.v_mps;
    mean_t /= history_.size();
    mean_v /= history_.size();
    double stt = 0, stv = 0;
    for (const Sample& s : history_) {
      stt += (s.t_s - mean_t) * (s.t_s - mean_t);
      stv += (s.t_s - mean_t) * (s.v_mps - mean_v);
    }
    const double slope = stt > 0 ? stv / stt : 0.0;
    v = mean_v + slope * (t_p - mean_t);
  } else {
    std::vector<double> predicted;
    predicted.reserve(history_.size());
    for (const Sample& s : history_) {
      const double dt = newest.t_s - s.t_s;
      const double a = dt > 0 ? (newest.v_mps - s.v_mps) / dt : 0.0;  // a[j] = 0
      predicted.push_back(s.v_mps + (t_p - s.t_s) * a);
    }
    if (options_.combine == PredictionCombine::Median) {
      const size_t mid = predicted.size() / 2;
      std::nth_element(predicted.begin(), predicted.begin() + mid, predicted.end());
      v = predicted[mid];
      if (predicted.size() % 2 == 0) {
        v = 0.5 * (v + *std::max_element(predicted.begin(), predicted.begin() + mid));
      }
    } else {
      v = std::accumulate(predicted.begin(), predicted.end(), 0.0) / predicted.size();
    }
  }
  return options_.clamp_negative ? std::max(v, 0.0) : v;
}

double PredictionEstimator::update(const Readout& r) {
  const double range_m = measure_.updateRange(r);
  const double step_m = measure_.angleRad(r) * range_m;
  const int64_t interval_us = started_ ? r.t_us - last_t_us_ : 0;
  started_ = true;
  last_t_us_ = r.t_us;

  const bool good = r.quality > options_.quality_threshold && r.integration_timespan_us > 0;
  if (good) {
    distance_m_ += step_m;
    // The interval the speed is the mean over, ending at the read.
    const int64_t span_us = options_.velocity == PredictionVelocity::ReadInterval ? interval_us
                                                                                 : r.integration_timespan_us;
    if (span_us > 0) {
      const double span_s = span_us * 1e-6;
      history_.push_back({r.t_us * 1e-6 - 0.5 * span_s, step_m / span_s});
      while (static_cast<int>(history_.size()) > std::max(options_.history, 1)) history_.pop_front();
    }
  } else if (history_.empty() || interval_us == 0) {
    distance_m_ += step_m;  // nothing to predict from yet: take what the sensor says
  } else {
    distance_m_ += predict((r.t_us - 0.5 * interval_us) * 1e-6) * interval_us * 1e-6;
  }
  return distance_m_;
}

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
  return set;
}

std::map<std::string, DistanceTrack> runEstimators(const EstimatorsOptions& options, const SensorLog& log) {
  std::map<std::string, DistanceTrack> tracks;
  for (NamedEstimator& e : makeEstimators(options)) tracks[e.name] = runEstimator(*e.estimator, log);
  return tracks;
}

}  // namespace tunnelsim::estimator
