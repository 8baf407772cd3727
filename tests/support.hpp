#pragma once
// Helpers shared by the suites: paths into the source tree and small scenario builders.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "sim/config/scenario_yaml.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(TUNNELSIM_SOURCE_DIR) + "/" + relative;
}

/// The field-test venue, scenes/passenger_tunnel.yaml.
inline render::Scene passengerTunnelScene() {
  return render::buildScene(sim::loadSceneOptions(sourcePath("scenes/passenger_tunnel.yaml")));
}

/// configs/floor_leds.yaml with its travel shortened.
inline sim::ScenarioConfig floorLeds(double distance_m) {
  sim::ScenarioConfig base = sim::loadScenario(sourcePath("configs/floor_leds.yaml"));
  base.trajectory.distance_m = distance_m;
  return base;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty folder named after the running test.
inline std::filesystem::path freshTestDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (prefix + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A uniformly random 8-bit texture (deterministic for a seed).
inline cv::Mat randomTexture(int rows, int cols, uint64_t seed) {
  cv::Mat m(rows, cols, CV_8U);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

/// The RMS of an image's difference from a reference, in the reference's standard deviations
/// (the texture's contrast): 0 is the same image.
inline double rmsInReferenceStds(const cv::Mat& image, const cv::Mat& reference) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(reference, mean, stddev);
  return cv::norm(image, reference, cv::NORM_L2) / std::sqrt(double(image.total())) / stddev[0];
}

/// A float from its IEEE-754 bits: how the firmware's pinned values are written down.
inline float floatFromBits(uint32_t bits) { return std::bit_cast<float>(bits); }

}  // namespace tunnelsim::test
