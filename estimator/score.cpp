#include "estimator/score.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tunnelsim::estimator {

double ReferenceTrack::at(int64_t t) const {
  if (t_us.empty()) throw std::invalid_argument("ReferenceTrack::at(): empty reference");
  if (t <= t_us.front()) return distance_m.front();
  if (t >= t_us.back()) return distance_m.back();
  const size_t hi = std::upper_bound(t_us.begin(), t_us.end(), t) - t_us.begin();
  const size_t lo = hi - 1;
  const double w = double(t - t_us[lo]) / double(t_us[hi] - t_us[lo]);
  return distance_m[lo] + w * (distance_m[hi] - distance_m[lo]);
}

Score score(const DistanceTrack& estimate, const ReferenceTrack& reference) {
  Score s;
  if (estimate.t_us.empty()) return s;
  double sum_sq = 0;
  for (size_t i = 0; i < estimate.t_us.size(); ++i) {
    const double e = estimate.distance_m[i] - reference.at(estimate.t_us[i]);
    sum_sq += e * e;
  }
  const double truth_m = reference.at(estimate.t_us.back());
  s.distance_m = estimate.distance_m.back();
  s.error_m = s.distance_m - truth_m;
  s.error_pct = truth_m != 0 ? 100.0 * s.error_m / truth_m : 0.0;
  s.rmse_m = std::sqrt(sum_sq / estimate.t_us.size());
  return s;
}

}  // namespace tunnelsim::estimator
