#pragma once
// Helpers shared by the suites: paths into the source tree and small scenario builders.

#include <opencv2/core.hpp>
#include <string>

#include "sim/config.hpp"

namespace tunnelsim::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(TUNNELSIM_SOURCE_DIR) + "/" + relative;
}

/// configs/floor_leds.yaml with its travel shortened.
inline sim::ScenarioConfig floorLeds(double distance_m) {
  sim::ScenarioConfig base = sim::loadScenario(sourcePath("configs/floor_leds.yaml"));
  base.trajectory.distance_m = distance_m;
  return base;
}

/// A uniformly random 8-bit texture (deterministic for a seed).
inline cv::Mat randomTexture(int rows, int cols, uint64_t seed) {
  cv::Mat m(rows, cols, CV_8U);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

}  // namespace tunnelsim::test
