// Tuning on stored logs: the search finds what the logs reward, held-out scores say what a
// setting is worth on a condition it was not tuned on, and the tune file is checked like any.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "estimator/autopilot_log.hpp"
#include "estimator/px4_ulog.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/experiments/tune.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

constexpr int64_t kPeriodUs = 100000;
constexpr int kRaw = 200;  // 1.14 m
constexpr double kRange = (1.07 * kRaw - 100) / 100.0;

estimator::Readout readout(int k, double speed, int quality) {
  estimator::Readout r;
  r.t_us = k * kPeriodUs;
  r.quality = quality;
  r.range_raw_cm = kRaw;
  r.frame_count_since_last_readout = 40;
  r.integration_timespan_us = kPeriodUs;
  r.pixel_flow_y_integral_rad = speed * kPeriodUs * 1e-6 / kRange;
  return r;
}

/// Readouts 41..80 have quality 90. In a "dark" run they saw nothing (zero flow) at a constant
/// speed, so a threshold above 90 (bridging them) is right; in a "ramp" run they are true at a
/// rising speed, so a threshold below 90 (measuring them) is right.
StoredRun storedRun(const std::string& id, const std::string& kind) {
  StoredRun run;
  run.id = id;
  run.labels = {{"surface", kind}, {"seed", id.substr(id.size() - 1)}};
  double distance = 0;
  for (int k = 1; k <= 120; ++k) {
    const bool middle = k > 40 && k <= 80;
    const double speed = kind == "ramp" ? 0.3 + 0.01 * k : 0.5;
    const double seen = kind == "dark" && middle ? 0.0 : speed;
    run.log.push_back(readout(k, seen, middle ? 90 : 255));
    distance += speed * kPeriodUs * 1e-6;
    run.truth.t_us.push_back(k * kPeriodUs);
    run.truth.distance_m.push_back(distance);
  }
  return run;
}

TuneSpec thresholdSpec() {
  TuneSpec spec;
  spec.file = "test";
  spec.estimator = "hold_last";
  TuneParameter p;
  p.key = "quality_threshold";
  p.grid = {"50", "150"};
  spec.parameters = {p};
  spec.fold_by = "surface";
  return spec;
}

TEST(Tune, HeldOutScoresShowWhatASettingIsWorthOnAnotherCondition) {
  const std::vector<StoredRun> runs = {storedRun("dark-1", "dark"), storedRun("dark-2", "dark"),
                                       storedRun("ramp-1", "ramp")};
  const TuneSpec spec = thresholdSpec();
  const TuneReport report = tune(spec, runs);
  ASSERT_EQ(report.evaluated.size(), 2u);
  EXPECT_EQ(report.best.values[0], "150");  // two dark runs outweigh one ramp
  ASSERT_EQ(report.folds.size(), 2u);
  // Held out "dark", tuned on the ramp alone: it measures the dark readouts and misses them.
  EXPECT_EQ(report.folds[0].label, "dark");
  EXPECT_EQ(report.folds[0].best.values[0], "50");
  EXPECT_NEAR(report.held_out_value.at("dark-1"), -100.0 * 40 / 120, 1e-6);
  EXPECT_EQ(report.folds[1].label, "ramp");
  EXPECT_EQ(report.folds[1].best.values[0], "150");
  EXPECT_LT(report.held_out_value.at("ramp-1"), -1.0);  // bridged a rising speed at its old value
  // What the in-sample score hides: each held-out fold does worse than the setting tuned on all.
  EXPECT_GT(report.held_out, report.best.objective + 5);
  EXPECT_EQ(report.base.values[0], "100");  // hold_last's default
}

TEST(Tune, NelderMeadRefinesAContinuousParameterToTheMinimum) {
  // The Kalman filter on a run whose flow at quality 255 is exact: the smaller its stated
  // flow noise, the closer it follows; the search must move off the coarse grid downwards.
  const std::vector<StoredRun> runs = {storedRun("ramp-1", "ramp"), storedRun("ramp-2", "ramp")};
  TuneSpec spec;
  spec.file = "test";
  spec.estimator = "kalman";
  TuneParameter p;
  p.key = "motion_noise_mps2_rt_hz";
  p.continuous = true, p.log = true, p.min = 1e-3, p.max = 10;
  p.grid = {"0.01", "1", "10"};
  spec.parameters = {p};
  spec.value = "rmse_m";
  spec.evaluations = 60;
  const TuneReport report = tune(spec, runs);
  EXPECT_GT(report.evaluated.size(), 3u);  // the grid, then the search
  double grid_best = 1e9;
  for (size_t i = 0; i < 3; ++i) grid_best = std::min(grid_best, report.evaluated[i].objective);
  EXPECT_LE(report.best.objective, grid_best);
  for (const TuneSetting& s : report.evaluated) {
    const double v = std::stod(s.values[0]);
    EXPECT_GE(v, p.min * (1 - 1e-12));
    EXPECT_LE(v, p.max * (1 + 1e-12));
  }
  // No folds named: the first label with two or more values (surface has one here).
  EXPECT_EQ(report.fold_by, "seed");
  EXPECT_EQ(report.folds.size(), 2u);
}

TEST(Tune, StatisticsOfTheRunValues) {
  EXPECT_DOUBLE_EQ(statistic(TuneStatistic::MeanAbs, {-1, 2, -3}), 2.0);
  EXPECT_DOUBLE_EQ(statistic(TuneStatistic::MaxAbs, {-1, 2, -3}), 3.0);
  EXPECT_DOUBLE_EQ(statistic(TuneStatistic::P90Abs, {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100}), 90.0);
  EXPECT_DOUBLE_EQ(statistic(TuneStatistic::P90Abs, {0, 10}), 9.0);
}

TEST(Tune, BestYamlIsADropInEstimatorsBlock) {
  const std::vector<StoredRun> runs = {storedRun("dark-1", "dark"), storedRun("ramp-1", "ramp")};
  const TuneSpec spec = thresholdSpec();
  const TuneReport report = tune(spec, runs);
  const YAML::Node best = YAML::Load(bestYaml(spec, report));
  estimator::EstimatorsOptions options;
  readEstimators(best["estimators"], "best.yaml", options);
  EXPECT_EQ(options.hold_last.quality_threshold, std::stoi(report.best.values[0]));
}

TEST(Tune, BadTuneFilesNameTheLineAndWhatWasExpected) {
  const std::filesystem::path dir = test::freshTestDir("tunnelsim_tune");
  auto issues = [&](const std::string& text) {
    std::ofstream(dir / "t.yaml") << text;
    try {
      loadTune((dir / "t.yaml").string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(issues("runs: x\nestimator: kalmann\nparameters: [{key: gate_sigma, grid: [3]}]\n")
                .find("t.yaml:2: estimator: expected one of standard, prediction, hold_last, imu_prediction, kalman"),
            std::string::npos);
  const std::string unknown = issues("runs: x\nestimator: kalman\nparameters:\n  - {key: gate, grid: [3]}\n");
  EXPECT_NE(unknown.find("t.yaml:4: parameters[0].key: 'gate' is not an option of this estimator"), std::string::npos)
      << unknown;
  EXPECT_NE(issues("runs: x\nestimator: kalman\nparameters:\n  - {key: gate_sigma, min: 5, max: 1}\n")
                .find("expected min < max"),
            std::string::npos);
  EXPECT_NE(issues("runs: x\nestimator: kalman\nparameters: [{key: gate_sigma, grid: [3]}]\nobjective: {statistic: median}\n")
                .find("objective.statistic: expected mean_abs, max_abs or p90_abs, got 'median'"),
            std::string::npos);
  EXPECT_NE(issues("estimator: kalman\nparameters: [{key: gate_sigma, grid: [3]}]\n").find("runs: missing"),
            std::string::npos);
  EXPECT_EQ(issues("runs: x\nestimator: kalman\nparameters: [{key: gate_sigma, grid: [3]}]\n"), "accepted");
}

TEST(Tune, RecordedFlightsTuneAsStoredRunsDo) {
  // The same three runs as flights: a PX4 ULog scored by a length measured by hand, a ULog
  // with its own ground truth, and a module CSV with its truth file.
  const std::filesystem::path dir = test::freshTestDir("tunnelsim_tune");
  std::vector<StoredRun> runs = {storedRun("dark-1", "dark"), storedRun("dark-2", "dark"), storedRun("ramp-1", "ramp")};
  for (StoredRun& run : runs) {  // as the PX4Flow reports them (int16, 1e-4 rad), which a log.csv holds exactly
    for (estimator::Readout& r : run.log) r.pixel_flow_y_integral_rad = std::round(r.pixel_flow_y_integral_rad * 1e4) / 1e4;
  }
  estimator::FlownPath walked;  // from where it started, at t = 0, as a ground truth topic runs
  walked.positions.push_back({0, 0, 0, 0});
  for (size_t k = 0; k < runs[1].truth.t_us.size(); ++k) walked.positions.push_back({runs[1].truth.t_us[k], runs[1].truth.distance_m[k], 0, 0});
  std::ofstream(dir / "dark1.ulg", std::ios::binary) << [&] {
    std::ostringstream out;
    estimator::writePx4ULog(out, runs[0].log, {}, {}, "test");
    return out.str();
  }();
  std::ofstream(dir / "dark2.ulg", std::ios::binary) << [&] {
    std::ostringstream out;
    estimator::writePx4ULog(out, runs[1].log, {}, walked, "test");
    return out.str();
  }();
  std::ofstream csv(dir / "ramp1.csv");
  estimator::writeLog(csv, runs[2].log);
  csv.close();
  std::ofstream truth(dir / "ramp1_truth.csv");
  truth << "t_us,distance_m\n";
  for (size_t k = 0; k < runs[2].truth.t_us.size(); ++k) truth << runs[2].truth.t_us[k] << "," << fmt::format("{}", runs[2].truth.distance_m[k]) << "\n";
  truth.close();
  std::ofstream(dir / "t.yaml") << "flights:\n"
                                   "  - {log: dark1.ulg, distance_m: " << fmt::format("{}", runs[0].truth.distance_m.back()) << ", labels: {surface: dark}}\n"
                                   "  - {log: dark2.ulg, labels: {surface: dark}}\n"
                                   "  - {log: ramp1.csv, truth: ramp1_truth.csv, labels: {surface: ramp}}\n"
                                   "estimator: hold_last\nparameters: [{key: quality_threshold, grid: [50, 150]}]\n";
  const TuneSpec spec = loadTune((dir / "t.yaml").string());
  const std::vector<StoredRun> flights = loadTuneRuns(spec);
  ASSERT_EQ(flights.size(), 3u);
  EXPECT_EQ(flights[2].log.size(), runs[2].log.size());
  TuneSpec same = thresholdSpec();
  same.fold_by = "surface";
  const TuneReport from_files = tune(spec, flights), in_memory = tune(same, runs);
  EXPECT_EQ(from_files.best.values, in_memory.best.values);
  ASSERT_EQ(from_files.folds.size(), 2u);
  EXPECT_EQ(from_files.folds[0].best.values, in_memory.folds[0].best.values);
  // The final errors are the same, whatever gave the truth (float32 logs against doubles).
  EXPECT_NEAR(from_files.best.objective, in_memory.best.objective, 1e-4);

  std::ofstream(dir / "bad.yaml") << "flights: [{log: dark1.ulg}]\nestimator: hold_last\nparameters: [{key: quality_threshold, grid: [50]}]\n";
  try {
    loadTuneRuns(loadTune((dir / "bad.yaml").string()));
    FAIL() << "no error";
  } catch (const estimator::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: flights[0]: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("carries no ground truth: give truth: or distance_m:"), std::string::npos) << e.what();
  }
}

TEST(Tune, AFlightsListIsCheckedLikeTheRest) {
  const std::filesystem::path dir = test::freshTestDir("tunnelsim_tune");
  auto issues = [&](const std::string& text) {
    std::ofstream(dir / "t.yaml") << text << "estimator: hold_last\nparameters: [{key: quality_threshold, grid: [50]}]\n";
    try {
      loadTune((dir / "t.yaml").string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(issues("runs: x\nflights: [{log: a.ulg}]\n").find("expected runs: or flights:, not both"), std::string::npos);
  EXPECT_NE(issues("flights: [{truth: t.csv}]\n").find("flights[0]: expected a map with log: FILE"), std::string::npos);
  EXPECT_NE(issues("flights: [{log: a.ulg, truth: t.csv, distance_m: 4}]\n").find("expected truth: or distance_m:, not both"),
            std::string::npos);
  EXPECT_NE(issues("flights: [{log: a.ulg, distance_m: -4}]\n").find("expected a distance > 0"), std::string::npos);
  EXPECT_NE(issues("flights: [{log: a.ulg, distance_m: 4}]\nobjective: {value: rmse_m}\n").find("has no track to take an RMSE along"),
            std::string::npos);
  EXPECT_EQ(issues("flights: [{log: a.ulg, distance_m: 4, labels: {surface: x}}]\n"), "accepted");
}

}  // namespace
}  // namespace tunnelsim::sim
