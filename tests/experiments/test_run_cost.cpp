// Absurd but valid configs are refused up front, with their estimate.

#include <gtest/gtest.h>

#include "sim/config/scenario_yaml.hpp"
#include "sim/experiments/batch_cost.hpp"
#include "sim/run/run_cost.hpp"
#include "sim/run/scenario.hpp"
#include "tests/support.hpp"

namespace tunnelsim::sim {
namespace {

TEST(RunCost, AShippedScenarioIsWithinTheLimits) {
  const ScenarioConfig c = test::floorLeds(50.0);
  const RunCost cost = estimateRun(c);
  EXPECT_EQ(cost.frames, Scenario::nominalFrames(c));
  EXPECT_NEAR(cost.readouts, 1010, 10);  // 101 s at 10 Hz
  EXPECT_EQ(exceedsLimits(cost, {}), "");
}

TEST(RunCost, TenKilometresLoggedAtAKilohertzIsRefusedWithItsNumbers) {
  ScenarioConfig c = test::floorLeds(10000.0);
  c.module.readout_rate_hz = 1000;
  const RunCost cost = estimateRun(c);
  EXPECT_EQ(cost.readouts, 20'000'000);  // 20,000 s at 1 kHz
  const std::string why = exceedsLimits(cost, {});
  EXPECT_NE(why.find("20000000 readouts"), std::string::npos) << why;
  EXPECT_NE(why.find("more memory than 8 GB"), std::string::npos) << why;
  EXPECT_NE(why.find("--no-limits"), std::string::npos) << why;
}

TEST(RunCost, ALargeWindowCostsItsPixels) {
  ScenarioConfig small = test::floorLeds(50.0), large = small;
  large.module.camera.window_px = 752;
  large.module.flow.method = FlowMethodKind::Klt;
  const double ratio = estimateRun(large).seconds / estimateRun(small).seconds;
  EXPECT_GT(ratio, 5.0);  // (752/256)² samples a frame
}

TEST(RunCost, ABatchOfTooManyRunsOrTooLongIsRefused) {
  const BatchSpec spec = loadBatch(test::sourcePath("configs/table1_short.yaml"));
  const BatchCost cost = estimateBatch(spec, expandBatch(spec), 2);
  EXPECT_EQ(cost.runs, 12);
  EXPECT_EQ(exceedsLimits(cost, {}), "");
  RunLimits few;
  few.max_runs = 10;
  EXPECT_NE(exceedsLimits(cost, few).find("the batch has 12 runs, more than 10"), std::string::npos);
  RunLimits short_day;
  short_day.max_seconds = 1;
  EXPECT_NE(exceedsLimits(cost, short_day).find("on its workers"), std::string::npos);
  // Sampling a few runs estimates the whole batch.
  const BatchCost sampled = estimateBatch(spec, expandBatch(spec), 2, 3);
  EXPECT_NEAR(double(sampled.total.frames) / cost.total.frames, 1.0, 0.05);
}

}  // namespace
}  // namespace tunnelsim::sim
