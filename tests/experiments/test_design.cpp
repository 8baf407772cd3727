// The design search: its space-filling unknowns, its file's errors, the screen and the
// confirmation on a tiny tunnel, the budget, and the Pareto front.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "sim/config/binder.hpp"
#include "sim/experiments/design.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

namespace fs = std::filesystem;

TEST(Design, TheUnknownsAreSampledSpaceFillingAndTheSameForTheSameSeed) {
  const auto a = haltonPoints(8, 3, 7), b = haltonPoints(8, 3, 7), c = haltonPoints(8, 3, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (size_t k = 0; k < 3; ++k) {
    // Along each axis, 8 points of a (shifted) van der Corput sequence in base 2, 3, 5 fall in
    // 8 different eighths for base 2, and no two points share a value.
    std::set<int> eighths;
    std::set<double> values;
    for (const auto& p : a) {
      ASSERT_GE(p[k], 0.0);
      ASSERT_LT(p[k], 1.0);
      eighths.insert(int(p[k] * 8));
      values.insert(p[k]);
    }
    if (k == 0) {
      EXPECT_EQ(eighths.size(), 8u);
    }
    EXPECT_EQ(values.size(), 8u);
  }
}

class DesignSearch : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::freshTestDir("tunnelsim_design"); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  /// One condition (the floor 1 m below, LEDs), one seed; the design file's body appended.
  fs::path designFile(const std::string& body) {
    write("base.yaml", "scene: " + test::sourcePath("scenes/concrete_tunnel.yaml") +
                           "\ntrajectory: {facing: floor, standoff_m: 1.0, distance_m: 1.0}\n"
                           "module: {lighting: leds, camera: {render_samples_per_binned_px: 1, surface_cache: true}}\n");
    write("conditions.yaml", "base: base.yaml\nmatrix:\n  - {name: seed, key: seed, values: [1]}\n");
    return write("design.yaml", "batch: conditions.yaml\n" + body);
  }
  fs::path dir_;
};

TEST_F(DesignSearch, ScreensEveryChoiceKeepsToTheBudgetAndConfirmsTheBest) {
  const DesignSpec spec = loadDesign(designFile(
      "choices:\n"
      "  sensor: {px4flow: {}, pmw3901: {module.flow.method: pmw3901}}\n"
      "  lights: {two_leds: {}, four_leds: {module.leds.offsets_m: [[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0], [0, -0.05, 0]]}}\n"
      "unknowns:\n  scene.materials.concrete_floor.contrast: {min: 0.1, max: 0.5}\n"
      "unknown_samples: 2\n"
      "constraints: {max_power_w: 20}\n"
      "objective: {percentile: 50, estimators: [standard]}\n"
      "fidelity: {screen_distance_m: 0.3, confirm_distance_m: 0.6, confirm_best: 2}\n").string());
  DesignOptions o;
  o.out_dir = (dir_ / "out").string();
  const DesignReport r = searchDesigns(spec, o);
  ASSERT_EQ(r.results.size(), 4u);  // 2 sensors × 2 light sets
  int feasible = 0, confirmed = 0;
  for (const DesignResult& d : r.results) {
    // Four LEDs of 1000 lm are 34 W: over the 20 W budget, so never flown.
    const bool four = d.label.find("four_leds") != std::string::npos;
    EXPECT_EQ(d.screen.feasible, !four) << d.label;
    if (!d.screen.feasible) {
      EXPECT_EQ(d.screen.runs, 0u);
      continue;
    }
    ++feasible;
    EXPECT_EQ(d.screen.runs, 2u);  // one condition × one seed × two samples of the unknowns
    EXPECT_EQ(d.screen.estimator, "standard");
    EXPECT_LT(d.screen.objective_pct, 20.0);
    // Two samples of the unknowns bracket the whole; one seed is the whole.
    EXPECT_LE(d.screen.unknowns_low_pct, d.screen.objective_pct);
    EXPECT_GE(d.screen.unknowns_high_pct, d.screen.objective_pct);
    EXPECT_LT(d.screen.unknowns_low_pct, d.screen.unknowns_high_pct);
    EXPECT_DOUBLE_EQ(d.screen.seeds_low_pct, d.screen.objective_pct);
    EXPECT_DOUBLE_EQ(d.screen.seeds_high_pct, d.screen.objective_pct);
    confirmed += d.confirmed;
  }
  EXPECT_EQ(feasible, 2);
  EXPECT_EQ(confirmed, 2);
  ASSERT_GE(r.best, 0);
  EXPECT_TRUE(r.results[r.best].confirmed);
  EXPECT_NEAR(r.rank_correlation, 1.0, 1.0);  // two designs: ±1
  // 2 designs screened and confirmed on 2 runs each, then the recommendation at the unknown's 2
  // ends, and on 2 samples and a seed the search did not use.
  EXPECT_EQ(r.runs, 2u * 2 + 2 * 2 + 2 + 2);
  ASSERT_TRUE(r.band_checked);
  EXPECT_EQ(r.held_out.runs, 2u);
  EXPECT_EQ(r.held_out.estimator, r.results[r.best].confirm.estimator);
  EXPECT_NE(r.held_out.objective_pct, r.results[r.best].confirm.objective_pct);  // other flights, another answer
  ASSERT_EQ(r.sensitivity.size(), 1u);
  const UnknownSwing& swing = r.sensitivity.front();
  EXPECT_EQ(swing.key, "scene.materials.concrete_floor.contrast");
  EXPECT_DOUBLE_EQ(swing.low, 0.1);
  EXPECT_DOUBLE_EQ(swing.high, 0.5);
  EXPECT_TRUE(std::isfinite(swing.low_pct) && std::isfinite(swing.high_pct));
  EXPECT_NE(swing.low_pct, swing.high_pct);  // a floor five times as textured is not flown the same
  // The confirmed recommendation's one condition (only seeds in the batch) holds both its runs.
  const DesignScore& c = r.results[r.best].confirm;
  ASSERT_EQ(c.conditions.size(), 1u);
  EXPECT_EQ(c.conditions[0].runs, 2u);
  EXPECT_DOUBLE_EQ(c.conditions[0].objective_pct, c.objective_pct);
  EXPECT_GT(c.conditions[0].mean.valid_frame_fraction, 0.0);
  ASSERT_EQ(c.sample_pct.size(), 2u);
  EXPECT_DOUBLE_EQ(std::min(c.sample_pct[0], c.sample_pct[1]), c.unknowns_low_pct);
  const std::string md = designMarkdown(spec, r);
  EXPECT_NE(md.find("**Recommended:**"), std::string::npos) << md;
  EXPECT_NE(md.find("over the budget"), std::string::npos) << md;
  EXPECT_NE(md.find("Its band: within each sample of the unknowns"), std::string::npos) << md;
  EXPECT_NE(md.find("Where it is bounded"), std::string::npos) << md;
  EXPECT_NE(md.find("The band checked: on the next 2 sample(s)"), std::string::npos) << md;
  EXPECT_NE(md.find("Measuring `scene.materials.concrete_floor.contrast` before the trip"), std::string::npos) << md;
  // The recommendation's scenario is its overrides on the base, the unknown at its middle.
  const ScenarioConfig flown = recommendedConfig(spec, r);
  EXPECT_DOUBLE_EQ(flown.trajectory.distance_m, 0.6);
  const std::string best = designBestYaml(spec, r);
  EXPECT_EQ(best.find("trajectory.distance_m"), std::string::npos) << best;  // the design, not the search's length
  // Run again: every evaluation is found done, nothing is flown twice.
  const DesignReport again = searchDesigns(spec, o);
  EXPECT_EQ(again.runs, 0u);
  EXPECT_EQ(designCsv(spec, again), designCsv(spec, r));
  // The unknowns changed, into the same folder: scored on the new runs only, as in a fresh one.
  DesignSpec changed = spec;
  changed.unknowns[0].min = 0.6, changed.unknowns[0].max = 0.8;
  const DesignReport reused = searchDesigns(changed, o);
  DesignOptions fresh = o;
  fresh.out_dir = (dir_ / "fresh").string();
  EXPECT_EQ(designCsv(changed, reused), designCsv(changed, searchDesigns(changed, fresh)));
  // Without the sensitivity pass, nothing is flown past the confirmation.
  DesignSpec quiet = spec;
  quiet.sensitivity = false;
  quiet.band_check = false;
  fresh.out_dir = (dir_ / "quiet").string();
  const DesignReport without = searchDesigns(quiet, fresh);
  EXPECT_TRUE(without.sensitivity.empty());
  EXPECT_FALSE(without.band_checked);
  EXPECT_EQ(without.runs, 2u * 2 + 2 * 2);
}

TEST_F(DesignSearch, ShardsScreenTheirShareAndTheWholeSearchTakesThemIn) {
  const DesignSpec spec = loadDesign(designFile(
      "choices:\n"
      "  sensor: {px4flow: {}, pmw3901: {module.flow.method: pmw3901}}\n"
      "  lights: {leds: {}, laser: {module.lighting: leds_and_structured_light}}\n"
      "unknowns:\n  scene.materials.concrete_floor.contrast: {min: 0.1, max: 0.5}\n"
      "fidelity: {screen_distance_m: 0.3, confirm_distance_m: 0.6, confirm_best: 2}\n").string());
  DesignOptions whole;
  whole.out_dir = (dir_ / "whole").string();
  const DesignReport plain = searchDesigns(spec, whole);
  std::vector<std::string> shards;
  size_t screened = 0;
  for (int k = 0; k < 2; ++k) {
    DesignOptions o;
    o.out_dir = (dir_ / fmt::format("shard_{}", k)).string();
    o.shard = k, o.shards = 2;
    const DesignReport part = searchDesigns(spec, o);
    EXPECT_TRUE(part.sharded);
    EXPECT_EQ(part.best, -1);  // a shard confirms nothing
    EXPECT_EQ(part.results.size(), 2u);  // combinations 0, 2 or 1, 3 of the four
    screened += part.runs;
    shards.push_back(o.out_dir);
  }
  DesignOptions merged;
  merged.out_dir = (dir_ / "merged").string();
  EXPECT_EQ(importEvaluations(shards, merged.out_dir), 4u);
  const DesignReport all = searchDesigns(spec, merged);
  EXPECT_EQ(designCsv(spec, all), designCsv(spec, plain));
  EXPECT_EQ(designMarkdown(spec, all), designMarkdown(spec, plain));
  EXPECT_EQ(screened + all.runs, plain.runs);  // no screening flown twice
  EXPECT_EQ(importEvaluations(shards, merged.out_dir), 0u);  // nothing it has already
}

TEST(Design, TheParetoFrontKeepsTheDesignsNothingBeatsOnEveryCount) {
  DesignReport r;
  auto add = [&](double objective, double power, double mass, bool feasible = true) {
    DesignResult d;
    d.screen.feasible = feasible;
    d.screen.estimator = "standard";
    d.screen.objective_pct = objective, d.screen.power_w = power, d.screen.mass_g = mass;
    r.results.push_back(d);
  };
  add(5, 20, 60);   // the most accurate
  add(10, 10, 60);  // the cheapest in power
  add(10, 10, 60);  // its equal: neither beats the other
  add(12, 20, 70);  // beaten by the first on every count
  add(1, 1, 1, false);  // over the budget: not a candidate
  EXPECT_EQ(paretoFront(r), (std::vector<int>{0, 1, 2}));
}

TEST(Design, TheShippedSewerSearchesLoad) {
  const DesignSpec spec = loadDesign(test::sourcePath("configs/design_dtss.yaml"));
  EXPECT_EQ(spec.choices.size(), 4u);  // facing, sensor, firmware, lights
  EXPECT_EQ(spec.unknowns.size(), 2u);
  EXPECT_GT(spec.max_power_w, 0);
  for (const char* what_if : {"configs/design_dtss_whatif.yaml", "configs/design_dtss_whatif_leds.yaml"}) {
    EXPECT_EQ(loadDesign(test::sourcePath(what_if)).conditions.file, spec.conditions.file) << what_if;
  }
}

TEST_F(DesignSearch, ABadDesignFileNamesTheLineAndTheKey) {
  const fs::path file = designFile("choices:\n  sensor: []\nranges:\n  module.leds.flux_lm: {min: 900, max: 100}\nobjectiv: {}\nsensitivity: maybe\n");
  try {
    loadDesign(file.string());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("design.yaml:6: objectiv: unknown key (did you mean 'objective'?)"), std::string::npos) << text;
    EXPECT_NE(text.find("design.yaml:3: choices.sensor: expected a map of named options"), std::string::npos) << text;
    EXPECT_NE(text.find("ranges.module.leds.flux_lm: expected min < max"), std::string::npos) << text;
    EXPECT_NE(text.find("design.yaml:7: sensitivity: expected true or false"), std::string::npos) << text;
  }
}

TEST_F(DesignSearch, ABudgetNoDesignMeetsIsAnErrorBeforeAnythingFlies) {
  // Either module, with its two LEDs at 100 lm, its lidar and its logger, draws over 3 W.
  const fs::path file = designFile("choices: {sensor: {px4flow: {}, pmw3901: {module.flow.method: pmw3901}}}\n"
                                   "ranges: {module.leds.flux_lm: {min: 100, max: 1500}}\n"
                                   "constraints: {max_power_w: 1, max_mass_g: 150}\n");
  try {
    loadDesign(file.string());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("design.yaml:4: constraints: no design keeps to the budget: the least power any needs is"),
              std::string::npos) << text;
  }
  // Within reach at the range's low end: the file loads.
  EXPECT_NO_THROW(loadDesign(designFile("ranges: {module.leds.flux_lm: {min: 100, max: 1500}}\n"
                                        "constraints: {max_power_w: 5}\n").string()));
}

}  // namespace
}  // namespace tunnelsim::sim
