#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <sstream>

#include "estimator/sensor_log.hpp"
#include "render/gl_workspace.hpp"
#include "sim/module/module_options.hpp"
#include "sim/run/run_output.hpp"
#include "sim/run/scenario.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

/// The mean of θ·r / integration timespan over a lit floor walk's steady readouts (m/s).
double meanFlowSpeed(const ScenarioConfig& c) {
  const RunResult r = Scenario(c).run();
  estimator::Measurement measure;
  double speed_sum = 0;
  int n = 0;
  for (const estimator::Readout& row : r.log) {
    const double range = measure.updateRange(row);
    if (row.t_us < 200000 || row.t_us > 4900000 || row.integration_timespan_us == 0) continue;
    speed_sum += measure.angleRad(row) * range / (row.integration_timespan_us * 1e-6);
    ++n;
  }
  EXPECT_GT(n, 40);
  EXPECT_GT(r.flow.mean_quality, 250);
  return speed_sum / n;
}

TEST(EndToEnd, FlowRateTimesRangeIsTheTrueSpeedOnALitFloor) {
  // 0.6 m/s at 1 m is exactly one binned pixel per 2.5 ms frame. At that speed the firmware's
  // half-pixel quantisation (pinned in Px4Flow tests) is exact, so what remains to check is the
  // geometry: focal length, axis swap, rad×10000 units, range calibration.
  ScenarioConfig c = test::floorLeds(3.0);
  c.trajectory.speed_mps = 0.6;
  EXPECT_NEAR(meanFlowSpeed(c), 0.6, 0.6 * 0.02);
}

TEST(EndToEnd, TheFlowIsAsAccurate5KilometresDownTheTunnel) {
  // The same walk at the start of a 5 km tunnel and at its far end: the same speed to 0.5 %.
  ScenarioConfig c = test::floorLeds(3.0);
  c.trajectory.speed_mps = 0.6;
  c.scene.tunnel.length_m = 5010;
  c.scene.tunnel.segment_m = 10;
  c.trajectory.start_x_m = 1;
  const double near = meanFlowSpeed(c);
  c.trajectory.start_x_m = 5000;
  const double far = meanFlowSpeed(c);
  EXPECT_NEAR(far, near, 0.005 * near);
  EXPECT_NEAR(far, 0.6, 0.6 * 0.02);
}

TEST(EndToEnd, FloorWithLedsStandardWithinThreePercentOverTenMetres) {
  Scenario scenario(test::floorLeds(10.0));
  const RunResult r = scenario.run();
  ASSERT_EQ(r.truth_distance_m, r.truth.back().distance_m);
  const estimator::Score s = r.scores.at("standard");
  EXPECT_LT(std::abs(s.error_pct), 3.0) << "standard " << s.distance_m << " m of " << r.truth_distance_m;
  EXPECT_GT(r.flow.valid_readout_fraction, 0.95);
}

TEST(EndToEnd, FewerRenderedSamplesPerBinnedPixelKeepTheFrame) {
  // Batches render one sample per 2×2 native pixels; the binned frame the firmware sees must be
  // the same picture: same level, the same texture in the same place.
  ScenarioConfig c = test::floorLeds(0.1);
  const cv::Mat native = Scenario(c).view(0.05, 40).frame;
  c.module.camera.render_samples_per_binned_px = 2;
  Scenario coarse(c);
  EXPECT_EQ(coarse.view(0.05, 0).native.radiance.rows, 128);
  const cv::Mat frame = coarse.view(0.05, 40).frame;
  cv::Mat a, b;
  native.convertTo(a, CV_32F);
  frame.convertTo(b, CV_32F);
  EXPECT_NEAR(cv::mean(a)[0], cv::mean(b)[0], 2.0);
  cv::Mat corr;
  cv::matchTemplate(a, b, corr, cv::TM_CCOEFF_NORMED);
  EXPECT_GT(corr.at<float>(0, 0), 0.9);
}

TEST(EndToEnd, StandoffByFacingOverridesTheCommonStandoff) {
  ScenarioConfig c = test::floorLeds(0.05);
  c.trajectory.facing = Facing::Ceiling;
  c.trajectory.standoff_by_facing_m.ceiling = 1.3;
  c.trajectory.standoff_by_facing_m.floor = 0.7;  // not the faced surface: ignored
  const RunResult r = Scenario(c).run();
  EXPECT_NEAR(r.truth.front().range_m, 1.3, 0.02);  // heave of the carrier moves it by millimetres
}

std::string logText(const RunResult& r) {
  std::ostringstream out;
  estimator::writeLog(out, r.log);
  return out.str();
}

TEST(EndToEnd, SameScenarioTwiceGivesAByteIdenticalLog) {
  const ScenarioConfig c = test::floorLeds(0.5);
  const std::string a = logText(Scenario(c).run());
  const std::string b = logText(Scenario(c).run());
  EXPECT_EQ(a, b);
  ScenarioConfig other = c;
  other.seed = c.seed + 1;
  EXPECT_NE(logText(Scenario(other).run()), a);  // the seed reaches the noise
}

TEST(EndToEnd, KltMethodRunsBehindTheSameInterface) {
  ScenarioConfig c = test::floorLeds(2.0);
  c.module.flow.method = FlowMethodKind::Klt;
  const RunResult r = Scenario(c).run();
  EXPECT_GT(r.flow.mean_quality, 100);
  // LK is sub-pixel by construction: no half-pixel snapping, so it lands close to the truth.
  EXPECT_LT(std::abs(r.scores.at("standard").error_pct), 5.0) << r.scores.at("standard").distance_m;
}

TEST(EndToEnd, APmw3901InThePx4FlowsPlaceMeasuresTheSameWalk) {
  ScenarioConfig px4flow = test::floorLeds(3.0), pmw3901 = px4flow;
  pmw3901.module.flow.method = FlowMethodKind::Pmw3901;
  const RunResult a = Scenario(px4flow).run(), b = Scenario(pmw3901).run();
  // Its own camera: 126 frames a second, and its own log.
  EXPECT_LT(b.times.frames, a.times.frames / 3 + 10);
  EXPECT_EQ(b.log.front().sensor, estimator::FlowSensorKind::Pmw3901);
  EXPECT_GT(b.flow.valid_readout_fraction, 0.95);
  EXPECT_LT(std::abs(b.scores.at("standard").error_pct), 3.0) << b.scores.at("standard").distance_m;
  // Its counts mean what the PX4Flow's integral does: the walk along x is flow about y, same sign.
  double ax = 0, ay = 0, bx = 0, by = 0;
  for (const estimator::Readout& r : a.log) ax += r.pixel_flow_x_integral_rad, ay += r.pixel_flow_y_integral_rad;
  for (const estimator::Readout& r : b.log) bx += r.pixel_flow_x_integral_rad, by += r.pixel_flow_y_integral_rad;
  EXPECT_GT(std::abs(ay), 10 * std::abs(ax));
  EXPECT_GT(ay * by, 0);
  EXPECT_NEAR(by, ay, 0.05 * std::abs(ay));
  // What the log says is all the estimators had: read back, it scores the same.
  std::stringstream csv;
  estimator::writeLog(csv, b.log);
  const estimator::SensorLog back = estimator::readLog(csv, "log.csv");
  RunResult replayed = b;
  replayed.log = back;
  scoreRun(pmw3901.estimators, replayed);
  for (const auto& [name, score] : b.scores) EXPECT_EQ(replayed.scores.at(name).distance_m, score.distance_m) << name;
}

TEST(EndToEnd, ACrownSensorBesideTheFloorsIsRenderedLoggedAndFused) {
  ScenarioConfig c = test::floorLeds(2.0);
  ExtraSensorOptions crown;
  crown.facing = Facing::Ceiling;
  crown.offset_m = {0.0, 0.0, -0.05};
  c.module.extra_sensors["crown"] = crown;
  render::GlWorkspaces workspaces;  // as a batch's worker draws: one workspace for each sensor
  Scenario scenario(c, workspaces);
  const RunResult r = scenario.run();
  ASSERT_EQ(r.extra_sensors.size(), 1u);
  const SensorResult& s = r.extra_sensors[0];
  EXPECT_EQ(s.name, "crown");
  ASSERT_EQ(s.log.size(), r.log.size());
  for (size_t k = 0; k < r.log.size(); ++k) ASSERT_EQ(s.log[k].t_us, r.log[k].t_us);
  // Its own lidar ranges the ceiling, not the floor.
  auto calibrated_m = [](const estimator::Readout& row) { return (1.07 * row.range_raw_cm - 100) / 100; };
  const double crown_range = calibrated_m(s.log.back()), floor_range = calibrated_m(r.log.back());
  EXPECT_GT(std::abs(crown_range - floor_range), 0.3) << crown_range << " " << floor_range;
  EXPECT_GT(s.flow.valid_readout_fraction, 0.9);
  // Alone, the crown's log measures the walk too.
  estimator::StandardEstimator standard;
  const double crown_only = estimator::runEstimator(standard, s.log).distance_m.back();
  EXPECT_NEAR(crown_only, r.truth_distance_m, 0.06 * r.truth_distance_m);
  // A replay of the two logs the run writes scores what the run scored.
  const auto dir = test::freshTestDir("crown");
  writeRunOutputs(dir.string(), c, r);
  const std::vector<std::string> extra_paths = extraSensorLogs(dir.string());
  ASSERT_EQ(extra_paths.size(), 1u);
  EXPECT_EQ(std::filesystem::path(extra_paths[0]).filename(), "log_crown.csv");
  const auto tracks = estimator::runEstimators(c.estimators, estimator::readLogFile((dir / "log.csv").string()),
                                               {estimator::readLogFile(extra_paths[0])});
  for (const auto& [name, track] : r.tracks) EXPECT_EQ(tracks.at(name).distance_m.back(), track.distance_m.back()) << name;
  // The module carries a second PX4Flow, lens and lidar, and the crown's LEDs.
  const ModuleCost cost = moduleCost(c.module), alone = moduleCost(test::floorLeds(2.0).module);
  EXPECT_NEAR(cost.mass_g - alone.mass_g, 17 + 4 + 22 + 2 * 8, 1e-9);
}

TEST(EndToEnd, ModulePlacedAtItsStandoffFromTheFacedSurface) {
  for (Facing f : {Facing::Floor, Facing::LeftWall, Facing::Ceiling}) {
    ScenarioConfig c = test::floorLeds(0.2);
    c.trajectory.facing = f;
    c.trajectory.standoff_m = 0.8;
    c.trajectory.heave_amplitude_m = 0.0;  // the carrier's bobbing would move the range
    c.trajectory.nod_amplitude_deg = 0.0;
    Scenario scenario(c);
    const RunResult r = scenario.run();
    EXPECT_NEAR(r.truth.front().range_m, 0.8, 1e-9);
  }
  ScenarioConfig far = test::floorLeds(0.2);
  far.trajectory.standoff_m = 5.0;
  EXPECT_THROW(Scenario{far}, ScenarioError);
}


TEST(EndToEnd, TheLoggedAccelerometerIncrementsSumToTheChangeOfSpeed) {
  ScenarioConfig c = test::floorLeds(3.0);
  c.trajectory.profile = SpeedProfile::Trapezoid;
  c.trajectory.speed_mps = 0.8;
  c.trajectory.accel_mps2 = 0.4;
  c.module.imu.bias_sigma_mps2 = 0.0;  // so the sum is the trajectory's own
  c.module.imu.bias_walk_mps2_rt_s = 0.0;
  Scenario scenario(c);
  const RunResult r = scenario.run();
  double dv_x = 0, dv_z = 0;
  int samples = 0;
  size_t k = 0;
  for (; k < r.log.size() && r.truth[k].t_us <= 2000000; ++k) {  // the 2 s of acceleration
    dv_x += r.log[k].imu_dv_x_mps;
    dv_z += r.log[k].imu_dv_z_mps;
    samples += r.log[k].imu_samples;
  }
  const double t = samples / c.module.imu.rate_hz;
  EXPECT_NEAR(t, r.truth[k - 1].t_us * 1e-6, 2.0 / c.module.imu.rate_hz);
  // The speed gained (the gait's surge on top of 0.4 m/s² × 2 s) within the scale error (1 %σ),
  // the nod's gravity leak and the noise.
  EXPECT_NEAR(dv_x, r.truth[k - 1].speed_mps, 0.05);
  EXPECT_NEAR(dv_z / t, -kGravity_mps2, 0.05 * kGravity_mps2);  // camera z points down at the floor
}

}  // namespace
}  // namespace tunnelsim::sim
