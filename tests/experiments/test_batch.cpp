#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "render/gl_backend.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/experiments/check.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/run/scenario.hpp"
#include "sim/config/binder.hpp"
#include "sim/experiments/fit.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

namespace fs = std::filesystem;

using test::slurp;

class Batch : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshTestDir("tunnelsim_batch");
    // A very short base scenario: 0.15 m of floor, so each run takes about a second.
    std::ofstream(dir_ / "base.yaml") << "scene: " << test::sourcePath("scenes/concrete_tunnel.yaml") << "\n"
                                      << "trajectory: {facing: floor, standoff_m: 1.0, distance_m: 0.15}\n"
                                      << "module: {lighting: leds}\n";
  }
  fs::path batchFile(const std::string& body) {
    std::ofstream(dir_ / "batch.yaml") << "base: base.yaml\n" << body;
    return dir_ / "batch.yaml";
  }
  const std::string kMatrix =
      "matrix:\n"
      "  - {name: lighting, key: module.lighting, values: [leds, no_leds]}\n"
      "  - {name: seed, key: seed, values: [1, 2]}\n"
      "table: {rows: lighting, columns: seed}\n";
  /// The fixture's matrix with a reference of `cells`, and a fit file of `body` on it.
  fs::path fitFile(const std::string& cells, const std::string& body) {
    std::ofstream(dir_ / "ref.yaml") << "cells:\n" << cells;
    batchFile(kMatrix + "reference: {file: ref.yaml, estimator: standard}\n");
    std::ofstream(dir_ / "fit.yaml") << "batch: batch.yaml\n" << body;
    return dir_ / "fit.yaml";
  }
  FitOptions fitOptions() {
    FitOptions o;
    o.out_dir = (dir_ / "fit").string();
    return o;
  }
  BatchOptions options(const std::string& out, int jobs = 1) {
    BatchOptions o;
    o.out_dir = (dir_ / out).string();
    o.jobs = jobs;
    o.write_runs = false;
    return o;
  }
  fs::path dir_;
};

TEST_F(Batch, MatrixExpandsInOrderWithReadableStableIds) {
  const BatchSpec spec = loadBatch(batchFile(kMatrix).string());
  const std::vector<BatchRun> runs = expandBatch(spec);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].labels.at("lighting"), "leds");
  EXPECT_EQ(runs[0].labels.at("seed"), "1");
  EXPECT_EQ(runs[1].labels.at("seed"), "2");  // the last axis varies fastest
  EXPECT_EQ(runs[2].labels.at("lighting"), "no_leds");
  EXPECT_EQ(runs[0].id.rfind("leds-1-", 0), 0u) << runs[0].id;

  // Adding a seed and a lighting value leaves the ids of the existing runs as they were.
  const BatchSpec grown = loadBatch(batchFile(
      "matrix:\n"
      "  - {name: lighting, key: module.lighting, values: [leds, no_leds, structured_light]}\n"
      "  - {name: seed, key: seed, values: [1, 2, 3]}\n").string());
  std::set<std::string> ids;
  for (const BatchRun& r : expandBatch(grown)) ids.insert(r.id);
  for (const BatchRun& r : runs) EXPECT_TRUE(ids.count(r.id)) << r.id;
}

TEST_F(Batch, VariantsCrossTheMatrixAndOverridesReachTheScenario) {
  const BatchSpec spec = loadBatch(batchFile(kMatrix +
                                             "overrides: {trajectory.speed_mps: 0.4}\n"
                                             "variants:\n"
                                             "  firmware: {}\n"
                                             "  gazebo: {module.flow.method: klt, scene.materials.concrete_floor.contrast: 0.5}\n")
                                       .string());
  const std::vector<BatchRun> runs = expandBatch(spec);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].labels.at("variant"), "firmware");
  EXPECT_EQ(runs[4].labels.at("variant"), "gazebo");
  const ScenarioConfig c = loadScenarioText(runScenarioText(spec, runs[5]), "run", dir_.string());
  EXPECT_EQ(c.module.flow.method, FlowMethodKind::Klt);
  EXPECT_DOUBLE_EQ(c.trajectory.speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(c.scene.materials.at("concrete_floor").contrast, 0.5);
  EXPECT_EQ(c.seed, 2u);
}

TEST_F(Batch, AnAxisOfSeveralKeysSetsThemTogether) {
  // Conditions that are not a full product: the floor at two contrasts, the ceiling at one.
  const BatchSpec spec = loadBatch(batchFile(
      "matrix:\n"
      "  - name: surface\n"
      "    key: [trajectory.facing, scene.materials.concrete_floor.contrast]\n"
      "    values: {floor_rough: [floor, 0.5], floor_smooth: [floor, 0.1], ceiling: [ceiling, 0.35]}\n").string());
  const std::vector<BatchRun> runs = expandBatch(spec);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].labels.at("surface"), "floor_smooth");
  const ScenarioConfig c = loadScenarioText(runScenarioText(spec, runs[1]), "run", dir_.string());
  EXPECT_EQ(c.trajectory.facing, Facing::Floor);
  EXPECT_DOUBLE_EQ(c.scene.materials.at("concrete_floor").contrast, 0.1);
  try {
    loadBatch(batchFile("matrix:\n  - {name: s, key: [trajectory.facing, seed], values: {a: [floor]}}\n").string());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("matrix[0].values.a: expected a list of 2 values, one per key"), std::string::npos)
        << e.what();
  }
}

TEST_F(Batch, BadBatchFilesAreReportedWithLines) {
  try {
    loadBatch(batchFile("matrixx: []\ntable: {rows: nope, columns: seed}\n").string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 3u);
    EXPECT_EQ(e.issues()[0].text(), (dir_ / "batch.yaml").string() + ":2: matrixx: unknown key (did you mean 'matrix'?)");
    EXPECT_NE(e.issues()[1].text().find("'nope' is not the name of a matrix axis"), std::string::npos);
  }
}

TEST_F(Batch, JobsAndShardsGiveTheSameRecords) {
  const BatchSpec spec = loadBatch(batchFile(kMatrix).string());
  const BatchSummary one = runBatch(spec, options("jobs1", 1));
  EXPECT_EQ(one.done, 4u);
  EXPECT_EQ(one.failed, 0u);
  runBatch(spec, options("jobs2", 2));
  const std::string reference = slurp(dir_ / "jobs1" / "runs.jsonl");
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 4);
  EXPECT_EQ(slurp(dir_ / "jobs2" / "runs.jsonl"), reference);

  for (int k = 0; k < 2; ++k) {
    BatchOptions o = options("shard" + std::to_string(k), 2);
    o.shard = k;
    o.shards = 2;
    EXPECT_EQ(runBatch(spec, o).done, 2u);
  }
  std::map<std::string, nlohmann::json> merged = readRuns((dir_ / "shard0").string());
  for (auto& [id, j] : readRuns((dir_ / "shard1").string())) merged[id] = j;
  writeRuns((dir_ / "merged").string(), merged);
  EXPECT_EQ(slurp(dir_ / "merged" / "runs.jsonl"), reference);
  // And the tables made from either are the same bytes.
  EXPECT_EQ(makeTables(spec, merged).markdown, makeTables(spec, readRuns((dir_ / "jobs1").string())).markdown);
}

TEST_F(Batch, WorkerProcessesGiveTheSameRecordsAsOneWorker) {
  // Processes first: this test's process has made no GL context yet, so jobs 2 forks.
  ASSERT_FALSE(render::glContextMadeInThisProcess());
  const BatchSpec spec = loadBatch(batchFile(kMatrix).string());
  const BatchSummary forked = runBatch(spec, options("processes", 2));
  EXPECT_EQ(forked.done, 4u);
  EXPECT_FALSE(render::glContextMadeInThisProcess());  // the workers rendered, not this process
  runBatch(spec, options("one", 1));
  EXPECT_TRUE(render::glContextMadeInThisProcess());
  EXPECT_EQ(slurp(dir_ / "processes" / "runs.jsonl"), slurp(dir_ / "one" / "runs.jsonl"));
}

TEST_F(Batch, ResumeAfterAnInterruptionGivesTheSameRecords) {
  const BatchSpec spec = loadBatch(batchFile(kMatrix).string());
  runBatch(spec, options("full"));
  const std::string full = slurp(dir_ / "full" / "runs.jsonl");
  // An interrupted batch: two runs recorded and a third torn mid-write by the kill.
  fs::create_directories(dir_ / "cut");
  std::istringstream lines(full);
  std::string a, b, c;
  std::getline(lines, a), std::getline(lines, b), std::getline(lines, c);
  std::ofstream(dir_ / "cut" / "runs.jsonl") << a << "\n" << b << "\n" << c.substr(0, c.size() / 2);
  BatchOptions o = options("cut");
  o.resume = true;
  const BatchSummary s = runBatch(spec, o);
  EXPECT_EQ(s.skipped, 2u);
  EXPECT_EQ(s.done, 2u);
  EXPECT_EQ(slurp(dir_ / "cut" / "runs.jsonl"), full);
}

TEST_F(Batch, AFolderResumedAfterItsFileChangedTablesOnlyTheFilesRuns) {
  const BatchSpec before = loadBatch(batchFile("matrix:\n  - {name: speed, key: trajectory.speed_mps, values: {slow: 0.5}}\n").string());
  runBatch(before, options("edited"));
  // The same label, another value: another run, which the edited file's tables must not mix in.
  const BatchSpec after = loadBatch(batchFile("matrix:\n  - {name: speed, key: trajectory.speed_mps, values: {slow: 0.6}}\n").string());
  BatchOptions o = options("edited");
  o.resume = true;
  EXPECT_EQ(runBatch(after, o).done, 1u);
  const std::string dir = (dir_ / "edited").string();
  EXPECT_EQ(readRuns(dir).size(), 2u);  // the earlier file's run is kept
  const auto runs = readBatchRuns(after, dir);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs.begin()->first, expandBatch(after).front().id);
}

TEST_F(Batch, ARunWithABadOverrideFailsAloneWithItsError) {
  const BatchSpec spec = loadBatch(batchFile(
      "matrix:\n  - {name: seed, key: seed, values: [1]}\n"
      "variants:\n  good: {}\n  bad: {trajectory.standof_m: 2}\n  worse: {trajectory.standoff_m: -1}\n").string());
  const BatchSummary s = runBatch(spec, options("mixed", 2));
  EXPECT_EQ(s.done, 3u);
  EXPECT_EQ(s.failed, 2u);
  const auto runs = readRuns((dir_ / "mixed").string());
  int ok = 0;
  for (const auto& [id, j] : runs) {
    if (j["labels"]["variant"] == "good") {
      EXPECT_EQ(j["status"], "ok");
      EXPECT_TRUE(j["result"].contains("estimators"));
      ++ok;
    } else {
      EXPECT_EQ(j["status"], "failed");
      const std::string error = j["error"];
      EXPECT_TRUE(error.find("unknown key (did you mean 'standoff_m'?)") != std::string::npos ||
                  error.find("expected a number > 0, got -1") != std::string::npos)
          << error;
    }
  }
  EXPECT_EQ(ok, 1);
}

TEST_F(Batch, ARunsConfigErrorNamesTheFileAndLineItsValueCameFrom) {
  // The run's scenario is generated text: its line numbers would point into nothing. An issue
  // is the batch file's at the override that set the value, else the base scenario's.
  const BatchSpec spec = loadBatch(batchFile(
      "overrides: {trajectory.distance_m: 0.1}\n"                         // line 2
      "matrix:\n"
      "  - {name: seed, key: seed, values: [1]}\n"
      "variants:\n"
      "  bad: {module.structured_light.offset_m: 0.065}\n"                 // line 6
      "  worse:\n"
      "    module.structured_light:\n"
      "      offset_m: [0, 0]\n"                                           // line 9
      "      pitch_deg: -1\n").string());                                 // line 10
  for (const BatchRun& run : expandBatch(spec)) {
    try {
      loadRunConfig(spec, run);
      FAIL() << run.id << ": expected a ConfigError";
    } catch (const ConfigError& e) {
      const std::string text = e.what(), in_batch = "batch.yaml (run " + run.id + "):";
      const std::string at = run.labels.at("variant") == "bad" ? "6" : "9";
      EXPECT_NE(text.find(in_batch + at + ": module.structured_light.offset_m: expected a list of 3 numbers"),
                std::string::npos) << text;
      if (run.labels.at("variant") == "worse")
        EXPECT_NE(text.find(in_batch + "10: module.structured_light.pitch_deg"), std::string::npos) << text;
    }
  }
  std::ofstream(dir_ / "base.yaml") << "scene: " << test::sourcePath("scenes/concrete_tunnel.yaml") << "\n"
                                    << "trajectory: {facing: floor, standoff_m: 1.0, distance_m: 0.15}\n"
                                    << "module:\n  lighting: leds\n  structured_light: {pitch_deg: -1}\n";  // line 5
  const BatchSpec bad_base = loadBatch(batchFile("matrix:\n  - {name: seed, key: seed, values: [1]}\n").string());
  const BatchRun run = expandBatch(bad_base).at(0);
  try {
    loadRunConfig(bad_base, run);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("base.yaml (run " + run.id + "):5: module.structured_light.pitch_deg"),
              std::string::npos) << e.what();
  }
}

TEST_F(Batch, TablesPutTheReferenceBesideEachCell) {
  std::ofstream(dir_ / "ref.yaml") << "cells:\n  leds: {'1': 0.15, '2': 0.15}\n";
  const BatchSpec spec = loadBatch(batchFile(kMatrix + "reference: {file: ref.yaml, estimator: standard}\n").string());
  runBatch(spec, options("t"));
  const BatchTables t = makeTables(spec, readRuns((dir_ / "t").string()));
  EXPECT_NE(t.markdown.find("| leds | standard |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("(field 0.15,"), std::string::npos) << t.markdown;
  EXPECT_NE(t.csv.find(",leds,standard,1,"), std::string::npos) << t.csv;
}

TEST_F(Batch, CheckSuiteFailsOnABreach) {
  std::ofstream(dir_ / "suite.yaml") << "batch: batch.yaml\nchecks:\n"
                                        "  - {name: lit, where: {lighting: leds}, metric: valid_readout_fraction, min: 0.9}\n"
                                        "  - {name: too_strict, where: {lighting: leds}, metric: abs_error_pct, max: -1}\n"
                                        "  - {name: none, where: {lighting: purple}, metric: distance_m, max: 1}\n";
  batchFile(kMatrix);
  const CheckSuite suite = loadCheckSuite((dir_ / "suite.yaml").string());
  runBatch(suite.batch, options("c"));
  const auto outcomes = evaluateChecks(suite, readRuns((dir_ / "c").string()));
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_TRUE(outcomes[0].passed) << outcomes[0].message;
  EXPECT_FALSE(outcomes[1].passed);
  EXPECT_FALSE(outcomes[2].passed);
  EXPECT_EQ(outcomes[2].message, "no run matches");
  const std::string xml = junitXml(suite, outcomes);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"2\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"tunnelsim.check\" name=\"too_strict\">"), std::string::npos);
}

TEST_F(Batch, ReferenceChecksScaleToTheFieldDistanceAndJudgeEveryCell) {
  // The runs cover 0.15 m; the reference says the field covered 1.5 m, so each run's distance
  // counts ten times over, and the leds cells (close to truth) sit near 1.5 m.
  std::ofstream(dir_ / "ref.yaml") << "ground_truth_m: 1.5\ncells:\n  '1': {leds: 1.5, no_leds: 1.0}\n  '2': {leds: 1.5, no_leds: 0.0}\n";
  batchFile("matrix:\n"
            "  - {name: lighting, key: module.lighting, values: [leds, no_leds]}\n"
            "  - {name: seed, key: seed, values: [1, 2]}\n"
            "table: {rows: seed, columns: lighting}\n"
            "reference: {file: ref.yaml, estimator: standard}\n");
  std::ofstream(dir_ / "suite.yaml") << "batch: batch.yaml\nchecks:\n"
                                        "  - {name: cells, metric: reference_error_m, per_cell: true, min: -0.4, max: 0.4}\n"
                                        "  - {name: order, metric: reference_order, max: 0, ordering_margin_m: 0.5}\n"
                                        "  - {name: dark, where: {lighting: no_leds}, metric: reference_error_m, per_cell: true, max: 0.4}\n";
  const CheckSuite suite = loadCheckSuite((dir_ / "suite.yaml").string());
  runBatch(suite.batch, options("r"));
  const auto runs = readRuns((dir_ / "r").string());
  const CellValues leds = cellValues(suite.batch, runs, {{"lighting", "leds"}, {"seed", "1"}}, "standard");
  ASSERT_EQ(leds.values_m.size(), 1u);
  for (const auto& [id, j] : runs) {
    if (j["labels"]["lighting"] != "leds" || j["labels"]["seed"] != "1") continue;
    const nlohmann::json& r = j["result"];
    EXPECT_NEAR(r["truth_distance_m"].get<double>(), 0.15, 0.01);
    // A 0.15 m run compared with the 1.5 m field: its distance counts ten times over.
    EXPECT_DOUBLE_EQ(leds.values_m[0],
                     r["estimators"]["standard"]["distance_m"].get<double>() * 1.5 / r["truth_distance_m"].get<double>());
  }

  const auto outcomes = evaluateChecks(suite, runs);
  ASSERT_EQ(outcomes.size(), 7u);  // four cells, the ordering, the two no_leds cells
  std::map<std::string, bool> passed;
  for (const CheckOutcome& o : outcomes) passed[o.name] = o.passed;
  EXPECT_TRUE(passed["cells[1/leds]"]);
  EXPECT_TRUE(passed["cells[2/no_leds]"]);   // the dark floor reads 0, as the reference says
  EXPECT_FALSE(passed["cells[1/no_leds]"]);  // 0 against 1.0
  // Row '1': 1.0 and 1.5 are within the margin, no order asked; row '2': no_leds (0) below leds.
  EXPECT_TRUE(passed["order"]) << outcomes[4].message;
  EXPECT_TRUE(passed.count("dark[1/no_leds]") && passed.count("dark[2/no_leds]"));
  EXPECT_FALSE(passed.count("dark[1/leds]"));  // `where` keeps a per-cell check to its cells
}

TEST(Fit, LevenbergMarquardtStepSolvesTheLinearisedProblem) {
  // Residuals r(x) = J x + c: the undamped step lands where the residual is orthogonal to J's
  // columns (the normal equations); damping shortens the step.
  Eigen::MatrixXd J(3, 2);
  J << 1, 0, 0, 2, 1, 1;
  const Eigen::Vector3d c(3, -2, 1);
  const Eigen::VectorXd step = levenbergMarquardtStep(J, c, 0.0);
  const Eigen::VectorXd after = J * step + c;
  EXPECT_LT((J.transpose() * after).norm(), 1e-6);
  EXPECT_LT(after.norm(), c.norm());
  EXPECT_LT(levenbergMarquardtStep(J, c, 10.0).norm(), 0.5 * step.norm());
  // A parameter no cell sees stays put.
  Eigen::MatrixXd blind(3, 2);
  blind << 1, 0, 2, 0, 3, 0;
  EXPECT_NEAR(levenbergMarquardtStep(blind, c, 0.1)[1], 0.0, 1e-9);
}

TEST(Fit, OrderingIsJudgedOnlyBetweenCellsFurtherApartThanTheMargin) {
  const std::vector<FitCell> cells = {{"ceiling", "leds", 13.0, 50.0},  {"ceiling", "no_leds", 32.8, 28.0},
                                      {"ceiling", "sl", 30.9, 27.0},    {"floor", "leds", 46.5, 20.0}};
  const std::vector<std::string> wrong = orderingViolations(cells, 1.0);
  ASSERT_EQ(wrong.size(), 2u);  // leds above no_leds and above sl; sl (27) below no_leds (28) as in the field
  EXPECT_NE(wrong[0].find("ceiling: leds"), std::string::npos) << wrong[0];
  EXPECT_TRUE(orderingViolations(cells, 40.0).empty());  // no pair differs by more than 40 m
}

TEST_F(Batch, ScansOfParametersSeenByDifferentRunsKeepEachRunsOverrides) {
  // Regression: restricting the matrix for one parameter's runs once rewrote the shared YAML
  // values of the batch, so later runs carried another label's value.
  const FitSpec spec = loadFit(fitFile("  leds: {'1': 0.15}\n  no_leds: {'1': 0.0}\n",
                                       "only: {seed: ['1']}\n"
                                       "parameters:\n"
                                       "  - {key: trajectory.standoff_m, start: 1.0, min: 0.9, max: 1.1, step: 0.1,\n"
                                       "     affects: {lighting: [no_leds]}}\n"
                                       "  - {key: module.leds.flux_lm, start: 1000, min: 500, max: 2000, step: 2, log: true,\n"
                                       "     affects: {lighting: [leds]}}\n")
                                   .string());
  const FitOptions o = fitOptions();
  scan(spec, 0, 1, o);
  scan(spec, 1, 1, o);
  const std::vector<FitPoint> again = scan(spec, 0, 0, o);  // after both restrictions
  ASSERT_EQ(again.size(), 1u);
  size_t records = 0;
  for (const auto& point : fs::directory_iterator(dir_ / "fit" / "points")) {
    for (const auto& [id, j] : readRuns(point.path().string())) {
      EXPECT_EQ(j["overrides"]["module.lighting"], j["labels"]["lighting"]) << id;
      ++records;
    }
  }
  EXPECT_EQ(records, 6u);  // three no_leds runs, three leds runs (the start point holds one of each)
}

TEST(ShippedConfigs, EveryScenarioAndBatchLoadsWithEveryRunsConfig) {
  // A key renamed or a bound tightened must not leave a shipped file behind: every scenario
  // loads, and every run of every batch resolves to a valid scenario.
  int scenarios = 0, batches = 0;
  for (const auto& entry : fs::directory_iterator(test::sourcePath("configs"))) {
    const std::string path = entry.path().string();
    const YAML::Node root = YAML::LoadFile(path);
    if (root["matrix"]) {
      const BatchSpec spec = loadBatch(path);
      for (const BatchRun& run : expandBatch(spec)) EXPECT_NO_THROW(loadRunConfig(spec, run)) << path << ": " << run.id;
      ++batches;
    } else if (root["scene"]) {
      EXPECT_NO_THROW(loadScenario(path)) << path;
      ++scenarios;
    }  // fits, checks, tunes and references are read by their own tests
  }
  EXPECT_GE(scenarios, 4);
  EXPECT_GE(batches, 6);
}

TEST(Fit, TheShippedFitStartsAtTheCalibratedVenue) {
  // A fit's starts are overrides: a start left behind by a re-calibration silently runs every
  // point of a scan or fit from the old value (the concrete's contrast once started at 0.39
  // after the venue moved to 0.42). Each run with every start applied must be the run as
  // configured.
  const FitSpec spec = loadFit(test::sourcePath("configs/table1_fit.yaml"));
  for (const BatchRun& run : expandBatch(spec.batch)) {
    BatchRun started = run;
    for (const FitParameter& p : spec.parameters)
      started.overrides.emplace_back(p.key, YAML::Node(fmt::format("{:.6g}", p.start)));
    ASSERT_EQ(dumpScenario(loadRunConfig(spec.batch, started)), dumpScenario(loadRunConfig(spec.batch, run)))
        << run.id;
  }
}

TEST_F(Batch, FitFilesAreCheckedWithLines) {
  const fs::path file = fitFile("  leds: {'1': 0.15}\n",
                                "iteratoins: 2\n"
                                "parameters:\n"
                                "  - {key: trajectory.standoff_m, start: 1.0, min: 0.0, max: 2.0, step: 1.5, log: true}\n"
                                "  - {key: scene.lamps.intensity_w_sr, start: 3, min: 0.1, max: 1, step: 0.1,\n"
                                "     affects: {lighting: [purple]}}\n");
  try {
    loadFit(file.string());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("fit.yaml:2: iteratoins: unknown key (did you mean 'iterations'?)"), std::string::npos) << text;
    EXPECT_NE(text.find("parameters[0].min: a log parameter needs min > 0"), std::string::npos) << text;
    EXPECT_NE(text.find("parameters[1].start: expected min <= start <= max"), std::string::npos) << text;
    EXPECT_NE(text.find("'purple' is not a label of axis 'lighting'"), std::string::npos) << text;
  }
}

TEST_F(Batch, FitMovesTowardsTheReferenceAndReportsSensitivities) {
  // One parameter, declared as seen by the leds runs only: the dark runs' sensitivity must be
  // exactly zero (they are not even re-run), and the fit must not end worse than it started.
  const FitSpec spec = loadFit(fitFile("  leds: {'1': 0.15}\n  no_leds: {'1': 0.0}\n",
                                       "only: {seed: ['1']}\n"
                                       "tolerance_m: 0.001\n"
                                       "iterations: 1\n"
                                       "parameters:\n"
                                       "  - {key: trajectory.standoff_m, start: 1.0, min: 0.6, max: 1.4, step: 0.1,\n"
                                       "     affects: {lighting: [leds]}}\n")
                                   .string());
  FitOptions o = fitOptions();
  std::vector<std::string> lines;
  o.log = [&](const std::string& line) { lines.push_back(line); };
  const FitReport r = fit(spec, o);
  ASSERT_EQ(r.best.cells.size(), 2u);
  // start (2 runs), the Jacobian column (the leds run only), then up to three trials of 2 runs
  EXPECT_GE(r.runs, 5u);
  EXPECT_LE(r.runs, 9u);
  EXPECT_LE(r.best.cost(), r.start.cost());
  ASSERT_EQ(r.sensitivity.rows(), 2);
  EXPECT_EQ(r.best.cells[1].column, "1");
  EXPECT_EQ(r.best.cells[1].row, "no_leds");
  EXPECT_EQ(r.sensitivity(1, 0), 0.0);
  EXPECT_NE(r.sensitivity(0, 0), 0.0);  // 10 cm closer changes the leds run's reading
  EXPECT_FALSE(lines.empty());
  const std::string md = fitMarkdown(spec, r);
  EXPECT_NE(md.find("| leds / 1 | 0.15 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Sensitivity"), std::string::npos) << md;
  EXPECT_NE(fitOverridesYaml(spec, r).find("trajectory.standoff_m: "), std::string::npos);
}

TEST_F(Batch, CrossValidationHoldsEachCellOutAndPredictsItFromTheOthersFit) {
  const FitSpec spec = loadFit(fitFile("  leds: {'1': 0.15}\n  no_leds: {'1': 0.0}\n",
                                       "only: {seed: ['1']}\n"
                                       "iterations: 1\n"
                                       "parameters:\n"
                                       "  - {key: trajectory.standoff_m, start: 1.0, min: 0.6, max: 1.4, step: 0.1}\n")
                                   .string());
  const CrossValidation cv = crossValidate(spec, fitOptions());
  ASSERT_EQ(cv.cells.size(), 2u);
  double squares = 0;
  for (const HeldOutCell& h : cv.cells) {
    EXPECT_TRUE(h.cell.held_out);
    squares += h.cell.residual() * h.cell.residual();
    // The fold's objective is the other cell alone; the held-out one is simulated at its point.
    ASSERT_EQ(h.fold.cells.size(), 2u);
    const FitCell& other = h.fold.cells[0].held_out ? h.fold.cells[1] : h.fold.cells[0];
    EXPECT_FALSE(other.held_out);
    EXPECT_DOUBLE_EQ(h.fold.cost(), other.residual() * other.residual());
    EXPECT_DOUBLE_EQ(h.fold.worst(), std::abs(other.residual()));
  }
  EXPECT_NE(cv.cells[0].cell.row, cv.cells[1].cell.row);
  EXPECT_DOUBLE_EQ(cv.rms_m(), std::sqrt(squares / 2));
  // Moved off the start: the first parameter a step up, and the search goes from there.
  FitOptions offset = fitOptions();
  offset.start_offset_steps = 1;
  offset.held_out = "leds / 1";
  EXPECT_DOUBLE_EQ(fit(spec, offset).start.values[0], 1.1);
  const std::string md = crossValidationMarkdown(spec, cv, cv.cells[0].fold);
  EXPECT_NE(md.find(fmt::format("RMS of the held-out residuals: {:.2f} m over 2 cells", cv.rms_m())), std::string::npos)
      << md;
}

}  // namespace
}  // namespace tunnelsim::sim

namespace tunnelsim::sim {
namespace {

TEST(BatchProgress, TheBarMovesWithinARunNotOnlyWhenItEnds) {
  const std::filesystem::path dir = test::freshTestDir("batch_progress");
  const std::string batch = (dir / "one.yaml").string();
  std::ofstream(batch) << "base: " << test::sourcePath("configs/floor_leds.yaml") << "\n"
                       << "overrides: {trajectory.distance_m: 1.0}\n"
                       << "matrix:\n  - {name: seed, key: seed, values: [1]}\n";
  BatchOptions o;
  o.out_dir = (dir / "out").string();
  o.write_runs = false;
  o.progress_interval_s = 0.005;
  std::vector<BatchProgress> seen;
  o.progress = [&](const BatchProgress& p) { seen.push_back(p); };
  runBatch(loadBatch(batch), o);
  ASSERT_FALSE(seen.empty());
  bool within_run = false;
  for (const BatchProgress& p : seen) within_run |= p.runs_done == 0 && p.frames_done > 0;
  EXPECT_TRUE(within_run);
  EXPECT_EQ(seen.back().runs_done, 1u);
  EXPECT_EQ(seen.back().frames_done, seen.back().frames_total);  // the total corrected to the real count
}

}  // namespace
}  // namespace tunnelsim::sim
