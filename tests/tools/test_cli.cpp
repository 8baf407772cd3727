#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <sys/wait.h>

#include "estimator/dataflash.hpp"
#include "estimator/ulog.hpp"
#include "support.hpp"

namespace tunnelsim {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string out, err;
};

using test::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshTestDir("tunnelsim_cli");
  }
  Outcome run(const std::string& args) {
    const std::string cmd = std::string(TUNNELSIM_CLI) + " " + args + " > " + (dir_ / "stdout").string() +
                            " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string shortScenario(double distance_m = 0.3) {
    return "scene: " + test::sourcePath("scenes/concrete_tunnel.yaml") +
           "\ntrajectory: {facing: floor, standoff_m: 1.0, distance_m: " + std::to_string(distance_m) + "}\n";
  }
  fs::path dir_;
};

TEST_F(Cli, RunWritesLogTruthAndResult) {
  const fs::path scenario = write("s.yaml", shortScenario());
  const Outcome o = run("run " + scenario.string() + " --out " + (dir_ / "out").string() + " --seed 4");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("standard"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "out/result.json"));
  for (const char* e : {"standard", "prediction"}) {
    for (const char* k : {"distance_m", "error_m", "rmse_m"}) EXPECT_TRUE(j["estimators"][e].contains(k));
  }
  EXPECT_TRUE(j["flow"].contains("mean_quality"));
  EXPECT_TRUE(j["flow"].contains("valid_readout_fraction"));
  EXPECT_NEAR(j["truth_distance_m"].get<double>(), 0.3, 1e-9);
  EXPECT_EQ(j["seed"].get<int>(), 4);
  const std::string log = slurp(dir_ / "out/log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')),
            "t_us,frame_count_since_last_readout,pixel_flow_x_integral_rad,pixel_flow_y_integral_rad,"
            "gyro_x_rate_integral_rad,gyro_y_rate_integral_rad,gyro_z_rate_integral_rad,"
            "integration_timespan_us,sonar_timestamp_us,ground_distance_m,gyro_temperature_degc,qual,"
            "range_raw_cm,imu_samples,imu_dv_x_mps,imu_dv_y_mps,imu_dv_z_mps");
  EXPECT_TRUE(fs::exists(dir_ / "out/truth.csv"));

  // The same log replayed gives the same standard distance.
  const Outcome replay = run("replay " + (dir_ / "out/log.csv").string() + " --truth " +
                             (dir_ / "out/truth.csv").string());
  ASSERT_EQ(replay.code, 0) << replay.err;
  const double standard = j["estimators"]["standard"]["distance_m"].get<double>();
  EXPECT_NE(replay.out.find(fmt::format("{:8.3f} m", standard)), std::string::npos) << replay.out;
}

TEST_F(Cli, AModuleOfTwoSensorsWritesALogEachAndReplaysFused) {
  const fs::path scenario =
      write("s.yaml", shortScenario() + "module:\n  extra_sensors:\n    crown: {facing: ceiling, flow: {method: pmw3901}}\n");
  const Outcome o = run("run " + scenario.string() + " --out " + (dir_ / "out").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string crown = slurp(dir_ / "out/log_crown.csv");
  EXPECT_EQ(crown.rfind("t_us,pmw_motion,pmw_delta_x,", 0), 0u) << crown.substr(0, 80);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "out/result.json"));
  EXPECT_EQ(j["extra_sensors"]["crown"]["method"], "pmw3901");
  const std::string truth = " --truth " + (dir_ / "out/truth.csv").string();
  const Outcome fused = run("replay " + (dir_ / "out/log.csv").string() + " --sensor " +
                            (dir_ / "out/log_crown.csv").string() + truth);
  ASSERT_EQ(fused.code, 0) << fused.err;
  for (const char* e : {"standard", "kalman"}) {
    const double d = j["estimators"][e]["distance_m"].get<double>();
    EXPECT_NE(fused.out.find(fmt::format("{:8.3f} m", d)), std::string::npos) << e << "\n" << fused.out;
  }
  // Logs that do not share their reads: exit 2 naming the problem.
  const fs::path shorter = write("short.csv", crown.substr(0, crown.rfind('\n', crown.size() - 2) + 1));
  const Outcome bad = run("replay " + (dir_ / "out/log.csv").string() + " --sensor " + shorter.string() + truth);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("each read is a row in every log"), std::string::npos) << bad.err;
}

TEST_F(Cli, DesignWritesItsReportBestYamlAndParetoPlot) {
  write("base.yaml", shortScenario() + "module: {lighting: leds}\n");
  write("conditions.yaml", "base: base.yaml\nmatrix:\n  - {name: seed, key: seed, values: [1]}\n");
  const fs::path design = write("design.yaml",
                                "batch: conditions.yaml\n"
                                "choices: {sensor: {px4flow: {}, pmw3901: {module.flow.method: pmw3901}}}\n"
                                "fidelity: {screen_distance_m: 0.3, confirm_distance_m: 0.3, confirm_best: 1}\n");
  const Outcome o = run("design " + design.string() + " --out " + (dir_ / "out").string() + " --jobs 1");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("**Recommended:**"), std::string::npos) << o.out;
  for (const char* f : {"design.md", "best.yaml", "designs.csv", "contact_sheet.png", "pareto.png"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  // The contact sheet: 3 surfaces × 4 lighting presets of what the recommendation sees.
  const cv::Mat sheet = cv::imread((dir_ / "out" / "contact_sheet.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(sheet.empty());
  EXPECT_GT(sheet.cols, sheet.rows);
  const Outcome bad = run("design " + write("bad.yaml", "batch: conditions.yaml\nchoices: 3\n").string() + " --out " +
                          (dir_ / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.yaml:2: choices: expected"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));  // nothing written
}

TEST_F(Cli, BadInputExitsTwoWithFileLineAndWritesNothing) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {shortScenario() + "trajectory_: 1\n", ":3: trajectory_: unknown key (did you mean 'trajectory'?)"},
      {shortScenario() + "seed: many\n", ":3: seed: expected a non-negative integer, got 'many'"},
      {"scene: " + test::sourcePath("scenes/concrete_tunnel.yaml") + "\ntrajectory: {standoff_m: 0}\n",
       ":2: trajectory.standoff_m: expected a number > 0, got 0"},
      {"scene: [\n", "YAML syntax error"},
  };
  for (const Case& c : cases) {
    const fs::path scenario = write("bad.yaml", c.yaml);
    const Outcome o = run("run " + scenario.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(o.code, 2) << c.yaml;
    EXPECT_NE(o.err.find(scenario.string()), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(c.expected), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }
  const Outcome missing = run("run " + (dir_ / "nope.yaml").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos);
  EXPECT_EQ(run("run").code, 2);  // usage error
}

TEST_F(Cli, BadFitFileOrScanKeyExitsTwoAndWritesNothing) {
  write("base.yaml", shortScenario());
  write("ref.yaml", "cells:\n  leds: {'1': 0.3}\n");
  write("batch.yaml", "base: base.yaml\nmatrix:\n  - {name: lighting, key: module.lighting, values: [leds]}\n"
                      "  - {name: seed, key: seed, values: [1]}\ntable: {rows: lighting, columns: seed}\n"
                      "reference: {file: ref.yaml}\n");
  const fs::path bad = write("fit.yaml", "batch: batch.yaml\nparameters:\n  - {key: seed, start: 1, min: 0, max: 2}\n");
  const Outcome o = run("fit " + bad.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("fit.yaml:3: parameters[0]: expected {key, start, min, max, step"), std::string::npos) << o.err;
  const fs::path good = write("fit.yaml", "batch: batch.yaml\nparameters:\n  - {key: trajectory.standoff_m, start: 1, min: 0.5, max: 1.4, step: 0.1}\n");
  const Outcome scan = run("fit " + good.string() + " --out " + (dir_ / "out").string() + " --scan trajectory.speed_mps");
  EXPECT_EQ(scan.code, 2);
  EXPECT_NE(scan.err.find("'trajectory.speed_mps' is not a parameter"), std::string::npos) << scan.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, TuneOnABatchWritesADropInBlockAndBadFilesExitTwo) {
  write("base.yaml", shortScenario());
  write("batch.yaml", "base: base.yaml\nmatrix:\n  - {name: lighting, key: module.lighting, values: [leds, no_leds]}\n"
                      "table: {rows: lighting, columns: lighting}\n");
  ASSERT_EQ(run("batch " + (dir_ / "batch.yaml").string() + " --out " + (dir_ / "runs").string()).code, 0);
  const fs::path bad = write("tune.yaml", "runs: runs\nestimator: kalman\nparameters:\n  - {key: gate, grid: [3]}\n");
  const Outcome refused = run("tune " + bad.string() + " --out " + (dir_ / "tuned").string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("tune.yaml:4: parameters[0].key: 'gate' is not an option of this estimator"),
            std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir_ / "tuned"));
  const fs::path empty = write("empty.yaml", "runs: nowhere\nestimator: kalman\nparameters: [{key: gate_sigma, grid: [3]}]\n");
  const Outcome no_runs = run("tune " + empty.string() + " --out " + (dir_ / "tuned").string());
  EXPECT_EQ(no_runs.code, 2);
  EXPECT_NE(no_runs.err.find("holds no runs.jsonl"), std::string::npos) << no_runs.err;

  const fs::path good = write("tune.yaml", "runs: runs\nestimator: hold_last\nparameters:\n"
                                           "  - {key: quality_threshold, grid: [50, 150]}\nfolds: {by: lighting}\n");
  const Outcome tuned = run("tune " + good.string() + " --out " + (dir_ / "tuned").string());
  ASSERT_EQ(tuned.code, 0) << tuned.err;
  EXPECT_NE(tuned.out.find("Held out: k-fold by `lighting`"), std::string::npos) << tuned.out;
  // best.yaml is an estimators block a replay (and the flight build) takes as it is.
  const Outcome replay = run("replay " + (dir_ / "runs/runs").string() + "/" +
                             fs::directory_iterator(dir_ / "runs/runs")->path().filename().string() +
                             "/log.csv --config " + (dir_ / "tuned/best.yaml").string());
  EXPECT_EQ(replay.code, 0) << replay.err;
  const Outcome header = run("flight-options " + (dir_ / "tuned/best.yaml").string() + " --out " +
                             (dir_ / "options.hpp").string());
  ASSERT_EQ(header.code, 0) << header.err;
  EXPECT_NE(slurp(dir_ / "options.hpp").find("o.hold_last.quality_threshold = "), std::string::npos);
}

TEST_F(Cli, TheUsersOwnEstimatorRunsThroughRunBatchReplayAndTune) {
  // The Python example (the paper's standard over the pipe), the C++ plug-in, and a program
  // that fails at the readout its option names.
  write("fails.py", "import sys\n"
                    "at = 0\n"
                    "for line in sys.stdin:\n"
                    "    if line.startswith('option fail_at '): at = int(line.split()[-1])\n"
                    "    if line.startswith('columns '): break\n"
                    "for k, line in enumerate(sys.stdin):\n"
                    "    if k + 1 == at: sys.exit('failing as told')\n"
                    "    print(0.0, flush=True)\n");
  const std::string estimators = fmt::format(
      "estimators:\n  external:\n"
      "    yours: {{command: [/usr/bin/python3, {}]}}\n"
      "    plugin: {{plugin: {}}}\n",
      test::sourcePath("examples/python/standard.py"), TUNNELSIM_STANDARD_PLUGIN);
  write("base.yaml", shortScenario() + estimators);
  const Outcome o = run("run " + (dir_ / "base.yaml").string() + " --out " + (dir_ / "one").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "one/result.json"));
  const double standard = j["estimators"]["standard"]["distance_m"].get<double>();
  EXPECT_GT(standard, 0.1);
  EXPECT_EQ(j["estimators"]["yours"]["distance_m"].get<double>(), standard);
  EXPECT_EQ(j["estimators"]["plugin"]["distance_m"].get<double>(), standard);
  EXPECT_NE(slurp(dir_ / "one/estimates.csv").find(",plugin_m,"), std::string::npos);

  // replay --config: the same estimators on the stored log.
  const Outcome replay = run("replay " + (dir_ / "one/log.csv").string() + " --config " + (dir_ / "base.yaml").string());
  ASSERT_EQ(replay.code, 0) << replay.err;
  for (const char* name : {"yours", "plugin"}) {
    EXPECT_NE(replay.out.find(fmt::format("  {:<31} {:8.3f} m", name, standard)), std::string::npos) << replay.out;
  }

  // A batch: the run whose estimator fails is recorded with the estimator and the readout; the other goes on.
  write("failing.yaml", shortScenario() + "estimators:\n  external:\n    flaky: {command: [/usr/bin/python3, fails.py], "
                        "options: {fail_at: 0}}\n");
  write("batch.yaml", "base: failing.yaml\nmatrix:\n  - {name: fail, key: estimators.external.flaky.options.fail_at, values: [0, 3]}\n"
                      "table: {rows: fail, columns: fail}\n");
  const Outcome batch = run("batch " + (dir_ / "batch.yaml").string() + " --out " + (dir_ / "runs").string());
  EXPECT_EQ(batch.code, 1) << batch.err;
  std::istringstream records(slurp(dir_ / "runs/runs.jsonl"));
  std::map<std::string, nlohmann::json> by_fail;
  for (std::string line; std::getline(records, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    by_fail[r["labels"]["fail"].get<std::string>()] = r;
  }
  ASSERT_EQ(by_fail.size(), 2u);
  EXPECT_EQ(by_fail["0"]["status"], "ok");
  EXPECT_EQ(by_fail["3"]["status"], "failed");
  EXPECT_NE(by_fail["3"]["error"].get<std::string>().find("estimator 'flaky', readout 3 "), std::string::npos)
      << by_fail["3"]["error"];
  EXPECT_NE(by_fail["3"]["error"].get<std::string>().find("failing as told"), std::string::npos);

  // tune sets its options; best.yaml names the program, so a replay takes it as it is.
  write("lit.yaml", "base: base.yaml\nmatrix:\n  - {name: lighting, key: module.lighting, values: [leds, no_leds]}\n"
                    "table: {rows: lighting, columns: lighting}\n");
  ASSERT_EQ(run("batch " + (dir_ / "lit.yaml").string() + " --out " + (dir_ / "lit").string()).code, 0);
  const fs::path tune = write("tune.yaml", "runs: lit\nestimator: yours\nestimators:\n  external:\n    yours: {command: "
                                               "[/usr/bin/python3, " + test::sourcePath("examples/python/standard.py") +
                                               "], options: {range_scale: 1.07}}\n" +
                                               "parameters:\n  - {key: range_scale, grid: [0.9, 1.07]}\nfolds: {by: lighting}\n");
  const Outcome tuned = run("tune " + tune.string() + " --out " + (dir_ / "tuned").string());
  ASSERT_EQ(tuned.code, 0) << tuned.err;
  const std::string best = slurp(dir_ / "tuned/best.yaml");
  EXPECT_NE(best.find("standard.py"), std::string::npos) << best;
  EXPECT_NE(best.find("range_scale: 1.07"), std::string::npos) << best;  // the module's own calibration wins
  const Outcome again = run("replay " + (dir_ / "one/log.csv").string() + " --config " + (dir_ / "tuned/best.yaml").string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find(fmt::format("  {:<31} {:8.3f} m", "yours", standard)), std::string::npos) << again.out;
  // The plug-in tunes the same way.
  const fs::path tune_plugin = write("tune_plugin.yaml", fmt::format("runs: lit\nestimator: plugin\nestimators:\n  external:\n"
                                                                     "    plugin: {{plugin: {}, options: {{range_offset_cm: -100}}}}\n"
                                                                     "parameters:\n  - {{key: range_offset_cm, grid: [-100, -60]}}\n",
                                                                     TUNNELSIM_STANDARD_PLUGIN));
  const Outcome plugin_tuned = run("tune " + tune_plugin.string() + " --out " + (dir_ / "tuned_plugin").string());
  ASSERT_EQ(plugin_tuned.code, 0) << plugin_tuned.err;
  EXPECT_NE(slurp(dir_ / "tuned_plugin/best.yaml").find("standard_plugin.so"), std::string::npos);

  // Bad names: a built-in's, or one no file can carry.
  write("clash.yaml", shortScenario() + "estimators:\n  external:\n    kalman_raw: {command: [x]}\n    Bad-Name: {plugin: x.so}\n"
                      "    both: {command: [x], plugin: x.so}\n");
  const Outcome clash = run("run " + (dir_ / "clash.yaml").string() + " --out " + (dir_ / "clash").string());
  EXPECT_EQ(clash.code, 2);
  for (const char* e : {"estimators.external.kalman_raw: a built-in estimator's name",
                        "estimators.external.Bad-Name: expected a name of lower-case letters",
                        "estimators.external.both.plugin: expected either command"}) {
    EXPECT_NE(clash.err.find(e), std::string::npos) << e << "\n" << clash.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "clash"));
}

TEST_F(Cli, ReplayTakesAPx4ULogByItsContentAndScoresItAgainstItsGroundTruth) {
  std::ostringstream out;
  estimator::ULogWriter w(out, 0);
  w.format("sensor_optical_flow:uint64_t timestamp;float[2] pixel_flow;float[3] delta_angle;uint32_t integration_timespan_us;"
           "uint8_t quality;uint8_t[3] _padding0");
  w.format("distance_sensor:uint64_t timestamp;float min_distance;float max_distance;float current_distance");
  w.format("vehicle_local_position_groundtruth:uint64_t timestamp;float x;float y;float z");
  const uint16_t flow = w.subscribe("sensor_optical_flow"), range = w.subscribe("distance_sensor");
  const uint16_t truth = w.subscribe("vehicle_local_position_groundtruth");
  for (int k = 1; k <= 20; ++k) {
    const uint64_t t = 100000 * k;
    w.data(range, estimator::PackedBytes().u64(t).f32(0.05f).f32(40).f32(2.0f).bytes());
    w.data(flow, estimator::PackedBytes().u64(t).f32(0.025f).f32(0).f32(0).f32(0).f32(0).u32(100000).u8(200).bytes());
    w.data(truth, estimator::PackedBytes().u64(t).f32(0.05f * k).f32(0).f32(0).bytes());
  }
  // Named .csv on purpose: the content decides.
  const fs::path log = write("flight.csv", out.str());
  const Outcome o = run("replay " + log.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("20 readouts from"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("standard"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("error"), std::string::npos) << o.out;  // scored against the log's own ground truth
  const fs::path cut = write("cut.ulg", out.str().substr(0, out.str().size() - 5));
  const Outcome bad = run("replay " + cut.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("cut.ulg: offset "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("truncated"), std::string::npos) << bad.err;
}

TEST_F(Cli, ReplayTakesAnArduPilotDataFlashLogAndADistanceMeasuredByHand) {
  std::ostringstream out;
  estimator::DataFlashWriter w(out);
  w.format(105, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY");
  w.format(106, "RFND", "QBfBBb", "TimeUS,Instance,Dist,Stat,Orient,Quality");
  for (int k = 1; k <= 20; ++k) {
    const uint64_t t = 100000 * k;
    w.write(106, estimator::PackedBytes().u64(t).u8(0).f32(2.0f).u8(4).u8(25).i8(100).bytes());
    w.write(105, estimator::PackedBytes().u64(t).u8(200).f32(0.25f).f32(0).f32(0).f32(0).bytes());
  }
  const fs::path log = write("flight.log", out.str());  // no extension the reader looks at
  const Outcome o = run("replay " + log.string() + " --distance 1");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("20 readouts from"), std::string::npos) << o.out;
  // 0.25 rad/s for 2 s at 2 m: 1 m, and the first readout takes the next one's interval
  EXPECT_NE(o.out.find("standard                           1.000 m  error  +0.000 m ( +0.00 %) against the given 1.000 m"),
            std::string::npos) << o.out;
  const fs::path cut = write("cut.bin", out.str().substr(0, out.str().size() - 5));
  const Outcome bad = run("replay " + cut.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("cut.bin: offset "), std::string::npos) << bad.err;
  EXPECT_EQ(run("replay " + log.string() + " --distance -3").code, 2);
}

/// The oracle's number for our field: JSON numbers, booleans, and 64-bit integers as decimal text.
double oracleNumber(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1 : 0;
  if (v.is_string()) return double(std::stoull(v.get<std::string>()));
  return v.get<double>();
}

TEST_F(Cli, RunWritesAULogThatAnIndependentReaderReadsFieldForField) {
  const fs::path oracle = test::sourcePath("tests/tools/oracles/dump_ulog.js");
  ASSERT_TRUE(fs::exists(oracle.parent_path() / "node_modules/@foxglove/ulog")) << "tools/bootstrap installs the oracle";
  const Outcome o = run("run " + write("s.yaml", shortScenario(0.5)).string() + " --out " + (dir_ / "out").string() + " --ulog");
  ASSERT_EQ(o.code, 0) << o.err;
  const fs::path ulg = dir_ / "out/flight.ulg";
  const std::string cmd = "node " + oracle.string() + " " + ulg.string() + " > " + (dir_ / "oracle.json").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json read = nlohmann::json::parse(slurp(dir_ / "oracle.json"));
  const estimator::ULogFile ours = estimator::readULogFile(ulg.string());

  // Every field of every sample of every topic, Foxglove's reading against ours.
  EXPECT_EQ(read["info"]["sys_name"], "TunnelSim");
  ASSERT_EQ(read["topics"].size(), ours.topics.size());
  size_t compared = 0;
  for (const nlohmann::json& topic : read["topics"]) {
    const estimator::ULogTopic* t = ours.topic(topic["name"].get<std::string>(), topic["multi_id"].get<uint8_t>());
    ASSERT_TRUE(t) << topic["name"];
    ASSERT_EQ(topic["samples"].size(), t->samples.size()) << t->name;
    for (size_t k = 0; k < t->samples.size(); ++k) {
      for (const estimator::ULogField& f : t->format->fields) {
        if (f.name.rfind("_padding", 0) == 0) continue;
        const nlohmann::json& v = topic["samples"][k].at(f.name);
        for (int i = 0; i < f.count; ++i) {
          const std::string name = f.is_array ? fmt::format("{}[{}]", f.name, i) : f.name;
          EXPECT_EQ(oracleNumber(f.is_array ? v.at(size_t(i)) : v), t->value(k, name)) << t->name << " " << k << " " << name;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 500u);  // four topics of 5 to 15 numbers, about ten samples each

  // And what it says is the run's log: the flow fields in float32, the lidar calibrated.
  const estimator::SensorLog log = estimator::readLogFile((dir_ / "out/log.csv").string());
  const nlohmann::json* flow = nullptr;
  const nlohmann::json* range = nullptr;
  for (const nlohmann::json& topic : read["topics"]) {
    if (topic["name"] == "sensor_optical_flow") flow = &topic;
    if (topic["name"] == "distance_sensor") range = &topic;
  }
  ASSERT_TRUE(flow && range);
  ASSERT_EQ((*flow)["samples"].size(), log.size());
  for (size_t k = 0; k < log.size(); ++k) {
    const nlohmann::json& f = (*flow)["samples"][k];
    EXPECT_EQ(oracleNumber(f["timestamp_sample"]), double(log[k].t_us));
    EXPECT_EQ(f["pixel_flow"][0].get<double>(), float(log[k].pixel_flow_x_integral_rad));
    EXPECT_EQ(f["pixel_flow"][1].get<double>(), float(log[k].pixel_flow_y_integral_rad));
    EXPECT_EQ(f["delta_angle"][1].get<double>(), float(log[k].gyro_y_rate_integral_rad));
    EXPECT_EQ(f["integration_timespan_us"].get<uint32_t>(), log[k].integration_timespan_us);
    EXPECT_EQ(f["quality"].get<int>(), log[k].quality);
    const double calibrated = (1.07 * log[k].range_raw_cm - 100) / 100;
    const double logged = (*range)["samples"][k]["current_distance"].get<double>();
    EXPECT_EQ(logged, log[k].range_raw_cm > 0 && calibrated > 0 ? float(calibrated) : 0.0f) << k;
  }

  // Replayed, the ULog gives the run's distances (float32 against the CSV's decimals).
  const Outcome replay = run("replay " + ulg.string());
  ASSERT_EQ(replay.code, 0) << replay.err;
  const nlohmann::json result = nlohmann::json::parse(slurp(dir_ / "out/result.json"));
  const double standard = result["estimators"]["standard"]["distance_m"].get<double>();
  EXPECT_NE(replay.out.find(fmt::format("standard                           {:.3f} m", standard)), std::string::npos)
      << replay.out << standard;
}

TEST_F(Cli, AScenarioFliesThePathAnotherRunLogged) {
  const Outcome a = run("run " + write("a.yaml", shortScenario(0.5)).string() + " --out " + (dir_ / "a").string() + " --ulog");
  ASSERT_EQ(a.code, 0) << a.err;
  const std::string flown = "scene: " + test::sourcePath("scenes/concrete_tunnel.yaml") +
                            "\ntrajectory: {carrier: recorded, log: a/flight.ulg, log_heading: north, facing: floor, standoff_m: 1.0}\n";
  const Outcome b = run("run " + write("b.yaml", flown).string() + " --out " + (dir_ / "b").string());
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json ra = nlohmann::json::parse(slurp(dir_ / "a/result.json"));
  const nlohmann::json rb = nlohmann::json::parse(slurp(dir_ / "b/result.json"));
  // The log holds the camera's pose at 100 Hz, float32: the same walk, the same flow.
  EXPECT_NEAR(rb["truth_distance_m"].get<double>(), ra["truth_distance_m"].get<double>(), 1e-3);
  const double sa = ra["estimators"]["standard"]["distance_m"].get<double>(), sb = rb["estimators"]["standard"]["distance_m"].get<double>();
  EXPECT_NEAR(sb, sa, 0.01) << sa << " " << sb;
  const Outcome printed = run("config " + (dir_ / "b.yaml").string());
  EXPECT_NE(printed.out.find("carrier: recorded"), std::string::npos) << printed.out;
}

TEST_F(Cli, StreamSendsALogAsMavlinkThatAnIndependentDecoderReads) {
  const fs::path oracle = test::sourcePath("tests/tools/oracles/mavlink_listen.js");
  ASSERT_TRUE(fs::exists(oracle.parent_path() / "node_modules/node-mavlink")) << "tools/bootstrap installs the oracle";
  const Outcome o = run("run " + write("s.yaml", shortScenario(0.5)).string() + " --out " + (dir_ / "out").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const estimator::SensorLog log = estimator::readLogFile((dir_ / "out/log.csv").string());
  // The decoder listens on a port of the loopback address it picks and says which.
  FILE* listener = popen(("node " + oracle.string() + " " + std::to_string(2 * log.size()) + " 10").c_str(), "r");
  ASSERT_TRUE(listener);
  char line[1 << 16];
  ASSERT_TRUE(std::fgets(line, sizeof line, listener));
  const int port = nlohmann::json::parse(line)["port"].get<int>();
  const auto start = std::chrono::steady_clock::now();
  const Outcome sent = run("stream " + (dir_ / "out/log.csv").string() + " --to 127.0.0.1:" + std::to_string(port));
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(sent.code, 0) << sent.err;
  std::string decoded;
  while (std::fgets(line, sizeof line, listener)) decoded += line;
  ASSERT_EQ(pclose(listener), 0);
  const nlohmann::json read = nlohmann::json::parse(decoded);
  EXPECT_EQ(read["counts"]["invalid"], 0);  // every checksum held
  EXPECT_EQ(read["counts"]["unknown"], 0);
  ASSERT_EQ(read["messages"].size(), 2 * log.size());
  // At the sensor's rate: the last readout goes out no sooner than the log's span after the first.
  EXPECT_GE(took_s, (log.back().t_us - log.front().t_us) * 1e-6);
  for (size_t k = 0; k < log.size(); ++k) {
    const nlohmann::json& range = read["messages"][2 * k];
    const nlohmann::json& flow = read["messages"][2 * k + 1];
    EXPECT_EQ(range["magic"], 0xFD);
    EXPECT_EQ(range["msgid"], 132);
    EXPECT_EQ(flow["msgid"], 106);
    EXPECT_EQ(range["seq"], (2 * k) % 256);
    EXPECT_EQ(flow["seq"], (2 * k + 1) % 256);
    EXPECT_EQ(flow["sysid"], 1);
    EXPECT_EQ(flow["compid"], 158);
    const nlohmann::json& f = flow["fields"];
    EXPECT_EQ(oracleNumber(f["time_usec"]), double(log[k].t_us));
    EXPECT_EQ(f["integration_time_us"].get<uint32_t>(), log[k].integration_timespan_us);
    EXPECT_EQ(f["integrated_x"].get<double>(), float(log[k].pixel_flow_x_integral_rad));
    EXPECT_EQ(f["integrated_y"].get<double>(), float(log[k].pixel_flow_y_integral_rad));
    EXPECT_EQ(f["integrated_ygyro"].get<double>(), float(log[k].gyro_y_rate_integral_rad));
    EXPECT_EQ(f["quality"].get<int>(), log[k].quality);
    EXPECT_EQ(f["temperature"].get<int>(), std::lround(log[k].gyro_temperature_degc * 100));
    const double calibrated = (1.07 * log[k].range_raw_cm - 100) / 100;
    EXPECT_EQ(f["distance"].get<double>(), log[k].range_raw_cm > 0 ? float(calibrated) : -1.0f) << k;
    const nlohmann::json& r = range["fields"];
    EXPECT_EQ(r["time_boot_ms"].get<int64_t>(), log[k].t_us / 1000);
    EXPECT_EQ(r["current_distance"].get<int>(), log[k].range_raw_cm > 0 ? std::lround(calibrated * 100) : 0) << k;
    EXPECT_EQ(r["orientation"], 25);
    EXPECT_EQ(r["max_distance"], 4000);
  }
  EXPECT_EQ(run("stream " + (dir_ / "out/log.csv").string() + " --to localhost").code, 2);  // an address and a port
}

TEST_F(Cli, ConfigPrintsTheResolvedScenario) {
  const Outcome o = run("config " + test::sourcePath("configs/floor_leds.yaml"));
  ASSERT_EQ(o.code, 0) << o.err;
  const fs::path printed = write("printed.yaml", o.out);
  const Outcome again = run("config " + printed.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.out, o.out);
  EXPECT_NE(o.out.find("value_threshold: 5000"), std::string::npos);
}

TEST_F(Cli, RenderWritesTheSensorFrameAndRawRadiance) {
  const fs::path scenario = write("s.yaml", shortScenario());
  const Outcome o = run("render " + scenario.string() + " --time 0.2 --out " + (dir_ / "f.png").string() +
                        " --raw " + (dir_ / "raw.png").string() + " --tiles " + (dir_ / "tiles.png").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const cv::Mat frame = cv::imread((dir_ / "f.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat raw = cv::imread((dir_ / "raw.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(frame.type(), CV_8U);
  EXPECT_EQ(frame.size(), cv::Size(64, 64));
  EXPECT_EQ(raw.type(), CV_16U);
  EXPECT_EQ(raw.size(), cv::Size(256, 256));
  EXPECT_GT(cv::mean(frame)[0], 20);
  const cv::Mat tiles = cv::imread((dir_ / "tiles.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(tiles.type(), CV_8UC3);
  EXPECT_EQ(tiles.size(), cv::Size(512, 512));
  EXPECT_NE(o.out.find("pass the feature check"), std::string::npos) << o.out;
  EXPECT_EQ(run("render " + scenario.string() + " --time 999 --out " + (dir_ / "g.png").string()).code, 2);
}

TEST_F(Cli, RenderShowsTheSettledExposureOfARun) {
  // The README's venue, 20 s into the walk: a run's AEC has long settled there at BRIGHT 20
  // (mean 80 of 255); the unsettled first frame it used to show was far from it.
  const std::string scenario = test::sourcePath("configs/passenger_tunnel.yaml");
  const fs::path out = dir_ / "lamps.png";
  ASSERT_EQ(run("render " + scenario + " --time 20 --out " + out.string()).code, 0);
  EXPECT_NEAR(cv::mean(cv::imread(out.string(), cv::IMREAD_UNCHANGED))[0], 80.0, 8.0);
}

}  // namespace
}  // namespace tunnelsim
