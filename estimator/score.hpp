#pragma once
// Scoring an estimate against a reference distance track (simulated truth, or a surveyed one).

#include "estimator/estimators.hpp"

namespace tunnelsim::estimator {

/// A reference distance over time, sorted by time; linearly interpolated between samples.
struct ReferenceTrack {
  std::vector<int64_t> t_us;
  std::vector<double> distance_m;
  double at(int64_t t_us) const;
};

struct Score {
  double distance_m = 0;  ///< final estimated distance
  double error_m = 0;     ///< final estimate minus final reference
  double error_pct = 0;   ///< error_m as % of the final reference
  double rmse_m = 0;      ///< RMS of estimate(t) − reference(t) over the estimate's samples
};

Score score(const DistanceTrack& estimate, const ReferenceTrack& reference);

/// A truth.csv (columns t_us and distance_m, any others ignored); throws LogError "file:line: ...".
ReferenceTrack readReferenceFile(const std::string& path);

}  // namespace tunnelsim::estimator
