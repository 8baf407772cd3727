#include "estimator/paper.hpp"

#include <algorithm>
#include <numeric>

namespace tunnelsim::estimator {

Real StandardEstimator::update(const Readout& r) {
  const Real range_m = measure_.updateRange(r);
  distance_m_ += measure_.angleRad(r) * range_m;
  return distance_m_;
}

PredictionEstimator::PredictionEstimator(PredictionOptions options)
    : options_(options), measure_(options.measurement) {}

void PredictionEstimator::remember(Sample s) {
  const int keep = std::clamp(options_.history, 1, kMaxPredictionHistory);
  while (count_ >= keep) first_ = (first_ + 1) % kMaxPredictionHistory, --count_;
  ring_[(first_ + count_) % kMaxPredictionHistory] = s;
  ++count_;
}

Real PredictionEstimator::predict(int64_t t2_p_us) const {
  if (count_ == 0) return 0;
  const Sample& newest = sample(count_ - 1);
  // Seconds from the newest sample's time to t (given as twice µs), exact until converted.
  auto since_newest = [&](int64_t t2_us) { return Real(t2_us - newest.t2_us) * Real(0.5e-6); };
  const Real t_p = since_newest(t2_p_us);
  Real v = 0;
  if (options_.combine == PredictionCombine::LeastSquares && count_ >= 2) {
    Real mean_t = 0, mean_v = 0;
    for (int i = 0; i < count_; ++i) mean_t += since_newest(sample(i).t2_us), mean_v += sample(i).v_mps;
    mean_t /= count_;
    mean_v /= count_;
    Real stt = 0, stv = 0;
    for (int i = 0; i < count_; ++i) {
      const Sample& s = sample(i);
      const Real t = since_newest(s.t2_us);
      stt += (t - mean_t) * (t - mean_t);
      stv += (t - mean_t) * (s.v_mps - mean_v);
    }
    const Real slope = stt > 0 ? stv / stt : Real(0);
    v = mean_v + slope * (t_p - mean_t);
  } else {
    std::array<Real, kMaxPredictionHistory> predicted;
    for (int i = 0; i < count_; ++i) {
      const Sample& s = sample(i);
      const Real t = since_newest(s.t2_us);  // ≤ 0
      const Real a = t < 0 ? (newest.v_mps - s.v_mps) / -t : Real(0);  // a[j] = 0
      predicted[i] = s.v_mps + (t_p - t) * a;
    }
    Real* const end = predicted.begin() + count_;
    if (options_.combine == PredictionCombine::Median) {
      const int mid = count_ / 2;
      std::nth_element(predicted.begin(), predicted.begin() + mid, end);
      v = predicted[mid];
      if (count_ % 2 == 0) v = Real(0.5) * (v + *std::max_element(predicted.begin(), predicted.begin() + mid));
    } else {
      v = std::accumulate(predicted.begin(), end, Real(0)) / count_;
    }
  }
  return options_.clamp_negative ? std::max(v, Real(0)) : v;
}

Real PredictionEstimator::update(const Readout& r) {
  const Real range_m = measure_.updateRange(r);
  const Real step_m = measure_.angleRad(r) * range_m;
  const int64_t interval_us = interval_.next_us(r);

  const bool good = goodFlow(r, options_.quality_threshold);
  if (good) {
    distance_m_ += step_m;
    // The interval the speed is the mean over, ending at the read.
    const int64_t span_us = options_.velocity == PredictionVelocity::ReadInterval ? interval_us
                                                                                 : r.integration_timespan_us;
    if (span_us > 0) {
      remember({2 * r.t_us - span_us, step_m / (span_us * Real(1e-6))});
    }
  } else if (count_ == 0 || interval_us == 0) {
    distance_m_ += step_m;  // nothing to predict from yet: take what the sensor says
  } else {
    distance_m_ += predict(2 * r.t_us - interval_us) * (interval_us * Real(1e-6));
  }
  return distance_m_;
}

}  // namespace tunnelsim::estimator
