#include "estimator/paper.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace tunnelsim::estimator {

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
  const int64_t interval_us = interval_.next_us(r);

  const bool good = goodFlow(r, options_.quality_threshold);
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

}  // namespace tunnelsim::estimator
