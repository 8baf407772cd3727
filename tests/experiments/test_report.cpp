#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "estimator/estimators.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/config/binder.hpp"
#include "sim/experiments/report.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

namespace fs = std::filesystem;

/// A batch file of two conditions (facing) × two seeds, its algorithm axis `gyro`.
BatchSpec twoFacings(const std::string& report = "report: {algorithm: [gyro]}\n") {
  const fs::path dir = test::freshTestDir("tunnelsim_report");
  std::ofstream(dir / "base.yaml") << "scene: " << test::sourcePath("scenes/concrete_tunnel.yaml") << "\n";
  std::ofstream(dir / "batch.yaml") << "base: base.yaml\nmatrix:\n"
                                    << "  - {name: facing, key: trajectory.facing, values: [floor, ceiling]}\n"
                                    << "  - {name: gyro, key: estimators.standard.gyro_compensation, values: {raw: false, derotated: true}}\n"
                                    << "  - {name: seed, key: seed, values: [1, 2]}\n"
                                    << report;
  return loadBatch((dir / "batch.yaml").string());
}

/// A run record: its labels, each estimator's error in %, and its diagnostics.
nlohmann::json run(int index, const std::string& facing, const std::string& gyro, int seed,
                   std::map<std::string, double> errors_pct, double valid_frames, double surface_mps) {
  nlohmann::json r;
  r["index"] = index;
  r["id"] = fmt::format("r{}", index);
  r["labels"] = {{"facing", facing}, {"gyro", gyro}, {"seed", std::to_string(seed)}};
  for (const auto& [name, e] : errors_pct) r["result"]["estimators"][name] = {{"error_pct", e}, {"distance_m", 0.0}};
  r["result"]["flow"] = {{"valid_frame_fraction", valid_frames}, {"mean_quality", 200.0}, {"rotation_share", 0.01}};
  r["result"]["lidar"] = {{"no_return_fraction", 0.0}};
  r["result"]["view"] = {{"surface_speed_mps", surface_mps}, {"mean_speed_mps", 1.0}};
  return r;
}

TEST(Report, RanksEachConditionsAlgorithmsAndNamesTheDominantMechanism) {
  const BatchSpec spec = twoFacings();
  std::map<std::string, nlohmann::json> runs;
  auto add = [&](const std::string& facing, const std::string& gyro, int seed, std::map<std::string, double> errors,
                 double valid_frames, double surface_mps) {
    const int i = int(runs.size());
    runs[fmt::format("r{}", i)] = run(i, facing, gyro, seed, errors, valid_frames, surface_mps);
  };
  for (int seed : {1, 2}) {
    // Over moving water, the derotated standard is best; on the dark ceiling, kalman.
    add("floor", "raw", seed, {{"standard", 40.0 + seed}, {"kalman", -30.0}}, 1.0, 0.4);
    add("floor", "derotated", seed, {{"standard", 10.0}, {"kalman", -30.0}}, 1.0, 0.4);
    add("ceiling", "raw", seed, {{"standard", -90.0}, {"kalman", -5.0 * seed}}, 0.2, 0.0);
    add("ceiling", "derotated", seed, {{"standard", -90.0}, {"kalman", -7.0}}, 0.2, 0.0);
  }
  const Report report = makeReport(spec, runs);
  EXPECT_NE(report.markdown.find("| floor | standard (derotated) | 10.0 % (± 0.0, worst +10.0) |"), std::string::npos)
      << report.markdown;
  EXPECT_NE(report.markdown.find("the view is water moving at +0.40 m/s"), std::string::npos);
  EXPECT_NE(report.markdown.find("| ceiling | kalman (derotated) | 7.0 % (± 0.0, worst -7.0) | kalman (raw) |"),
            std::string::npos);
  EXPECT_NE(report.markdown.find("| 2 | kalman (raw) | 7.5 % | 3.5 | -10.0 % |"), std::string::npos);
  EXPECT_NE(report.markdown.find("80 % of the frames fail the firmware's tests"), std::string::npos);
  // kalman (derotated): 30 and 7 → 18.5; kalman (raw): 30 and 7.5; standard (derotated): 10 and 90.
  EXPECT_NE(report.markdown.find("**Overall:** kalman (derotated) has the lowest mean |error| over all conditions, 18.5 %"),
            std::string::npos);
  EXPECT_NE(report.csv.find("\"floor\",standard (derotated),1,10.000,0.000,10.000,2,"), std::string::npos) << report.csv;
}

TEST(Report, EachConditionSaysWhatItsModuleCostsInPowerAndMass) {
  const BatchSpec spec = twoFacings();
  std::map<std::string, nlohmann::json> runs;
  for (int i = 0; i < 2; ++i) {
    runs[fmt::format("r{}", i)] = run(i, "floor", "raw", i + 1, {{"standard", 5.0}}, 1.0, 0.0);
    runs[fmt::format("r{}", i)]["result"]["module"] = {{"power_w", 18.0 + i}, {"mass_g", 64.0}};
  }
  runs["r2"] = run(2, "ceiling", "raw", 1, {{"standard", 5.0}}, 1.0, 0.0);  // a record from before: no module
  const Report report = makeReport(spec, runs);
  EXPECT_NE(report.markdown.find("| dominant reason | module |"), std::string::npos) << report.markdown;
  EXPECT_NE(report.markdown.find("| 18.5 W, 64 g |"), std::string::npos) << report.markdown;  // the mean of the seeds
  EXPECT_NE(report.markdown.find("module 18.5 W, 64 g."), std::string::npos);
  EXPECT_NE(report.markdown.find("module —."), std::string::npos);
  EXPECT_NE(report.csv.find(",18.500,64.0\n"), std::string::npos) << report.csv;
}

TEST(Report, AFailedRunIsCountedAndTheRestReported) {
  const BatchSpec spec = twoFacings();
  std::map<std::string, nlohmann::json> runs;
  runs["a"] = run(0, "floor", "raw", 1, {{"standard", 5.0}}, 1.0, 0.0);
  runs["b"] = {{"index", 1}, {"id", "b"}, {"labels", {{"facing", "ceiling"}, {"gyro", "raw"}, {"seed", "1"}}}};
  const Report report = makeReport(spec, runs);
  EXPECT_NE(report.markdown.find("| ceiling | — | all 1 runs failed |"), std::string::npos) << report.markdown;
  EXPECT_NE(report.markdown.find("| floor | standard (raw) |"), std::string::npos);
}

TEST(Report, NoReportUnlessTheBatchAsksAndAnUnknownAxisIsAConfigError) {
  EXPECT_TRUE(makeReport(twoFacings(""), {}).markdown.empty());
  try {
    twoFacings("report: {algorithm: [gyros]}\n");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("report.algorithm: 'gyros' is not the name of a matrix axis"), std::string::npos)
        << e.what();
  }
}

TEST(Report, EveryEstimatorAlsoRunsWithItsGyroCompensationTheOtherWay) {
  estimator::EstimatorsOptions o;
  o.compare_gyro_compensation = true;
  std::vector<std::string> names;
  for (const auto& e : estimator::makeEstimators(o)) names.push_back(e.name);
  for (const char* n : {"standard_derotated", "prediction_derotated", "hold_last_derotated", "imu_prediction_derotated",
                        "kalman_raw"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  // The other way is the same estimator with the switch flipped: same distances on a log.
  estimator::SensorLog log;
  for (int k = 1; k <= 50; ++k) {
    estimator::Readout r;
    r.t_us = k * 100000;
    r.frame_count_since_last_readout = 40;
    r.integration_timespan_us = 100000;
    r.quality = 200;
    r.pixel_flow_x_integral_rad = 0.03f;
    r.gyro_x_rate_integral_rad = 0.01f;
    r.range_raw_cm = 200;
    log.push_back(r);
  }
  const auto tracks = estimator::runEstimators(o, log);
  estimator::EstimatorsOptions flipped;
  flipped.standard.gyro_compensation = true;
  EXPECT_EQ(tracks.at("standard_derotated").distance_m, estimator::runEstimators(flipped, log).at("standard").distance_m);
  EXPECT_NE(tracks.at("standard_derotated").distance_m.back(), tracks.at("standard").distance_m.back());
}


TEST(Report, NamedVariantsAreConditionsNotSeeds) {
  const fs::path dir = test::freshTestDir("tunnelsim_report_variants");
  std::ofstream(dir / "base.yaml") << "scene: " << test::sourcePath("scenes/concrete_tunnel.yaml") << "\n";
  std::ofstream(dir / "batch.yaml") << "base: base.yaml\n"
                                    << "variants: {one: {}, pair: {module.lighting: no_leds}}\n"
                                    << "matrix:\n  - {name: seed, key: seed, values: [1, 2]}\n"
                                    << "report: {algorithm: []}\n";
  const BatchSpec spec = loadBatch((dir / "batch.yaml").string());
  std::map<std::string, nlohmann::json> runs;
  for (int i = 0; i < 4; ++i) {
    nlohmann::json r = run(i, "floor", "raw", 1 + i % 2, {{"standard", i < 2 ? 10.0 : 50.0}}, 1.0, 0.0);
    r["labels"] = {{"variant", i < 2 ? "one" : "pair"}, {"seed", std::to_string(1 + i % 2)}};
    runs[fmt::format("r{}", i)] = r;
  }
  const Report report = makeReport(spec, runs);
  EXPECT_NE(report.markdown.find("2 conditions (variant)"), std::string::npos) << report.markdown;
  EXPECT_NE(report.markdown.find("| one | standard | 10.0 %"), std::string::npos) << report.markdown;
  EXPECT_NE(report.markdown.find("| pair | standard | 50.0 %"), std::string::npos) << report.markdown;
}

}  // namespace
}  // namespace tunnelsim::sim
