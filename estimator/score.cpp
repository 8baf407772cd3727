#include "estimator/score.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "estimator/csv.hpp"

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

ReferenceTrack readReferenceFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LogError(fmt::format("{}: cannot open truth", path));
  std::string line;
  if (!std::getline(in, line)) throw LogError(fmt::format("{}:1: empty truth, expected a header", path));
  const std::vector<std::string> header = csv::cells(line);
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw LogError(fmt::format("{}:1: header lacks column '{}'", path, name));
    return size_t(it - header.begin());
  };
  const size_t t_col = column("t_us"), d_col = column("distance_m");
  ReferenceTrack track;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> row = csv::cells(line);
    const std::string where = fmt::format("{}:{}", path, n);
    if (row.size() != header.size()) {
      throw LogError(fmt::format("{}: expected {} cells, got {}", where, header.size(), row.size()));
    }
    const int64_t t = csv::number<int64_t>(row[t_col], where, "t_us");
    if (!track.t_us.empty() && t <= track.t_us.back()) {
      throw LogError(fmt::format("{}: column 't_us': must increase (got {} after {})", where, t, track.t_us.back()));
    }
    track.t_us.push_back(t);
    track.distance_m.push_back(csv::number<double>(row[d_col], where, "distance_m"));
  }
  if (track.t_us.empty()) throw LogError(fmt::format("{}: no rows", path));
  return track;
}

}  // namespace tunnelsim::estimator
