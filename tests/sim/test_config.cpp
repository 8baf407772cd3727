#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/config/scenario_yaml.hpp"
#include "sim/run/scenario.hpp"
#include "sim/module/module_options.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

namespace fs = std::filesystem;

ScenarioConfig fromText(const std::string& text) {
  return loadScenarioText(text, "s.yaml", test::sourcePath("configs"));
}

std::vector<std::string> issuesOf(const std::string& text) {
  try {
    fromText(text);
  } catch (const ConfigError& e) {
    std::vector<std::string> out;
    for (const ConfigIssue& i : e.issues()) out.push_back(i.text());
    return out;
  }
  return {};
}

const std::string kScene = "scene: ../scenes/concrete_tunnel.yaml\n";

TEST(Config, ShippedScenarioLoads) {
  const ScenarioConfig c = loadScenario(test::sourcePath("configs/floor_leds.yaml"));
  EXPECT_EQ(c.trajectory.facing, Facing::Floor);
  EXPECT_DOUBLE_EQ(c.trajectory.standoff_m, 1.0);
  EXPECT_DOUBLE_EQ(c.trajectory.distance_m, 50.0);
  EXPECT_DOUBLE_EQ(c.trajectory.speed_mps, 0.5);
  EXPECT_EQ(c.module.lighting, LightingPreset::Leds);
  EXPECT_EQ(c.scene.materials.count("concrete_floor"), 1u);
}

TEST(Config, UnknownKeyGetsLineAndSuggestion) {
  const auto issues = issuesOf(kScene + "trajectory:\n  speed_mp: 0.5\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0], "s.yaml:3: trajectory.speed_mp: unknown key (did you mean 'speed_mps'?)");
}

TEST(Config, APx4FlowWindowMustBinTo64Pixels) {
  const auto issues = issuesOf(kScene + "module:\n  camera: {window_px: 752}\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:3: module.camera.window_px: the PX4Flow firmware computes flow on a 64x64", 0), 0u)
      << issues[0];
  EXPECT_TRUE(issuesOf(kScene + "module:\n  camera: {window_px: 752}\n  flow: {method: klt}\n").empty());
}

TEST(Config, APmw3901IsAFlowMethodWithItsOwnBoundedKeys) {
  const ScenarioConfig c =
      fromText(kScene + "module:\n  flow:\n    method: pmw3901\n    pmw3901: {frame_rate_hz: 100, squal_min: 30}\n");
  EXPECT_EQ(c.module.flow.method, FlowMethodKind::Pmw3901);
  EXPECT_EQ(c.module.flow.pmw3901.squal_min, 30);
  EXPECT_EQ(flowCamera(c.module).frame_rate_hz, 100);
  const auto issues = issuesOf(kScene + "module:\n  flow:\n    pmw3901:\n      search_px: 0\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:5: module.flow.pmw3901.search_px: ", 0), 0u) << issues[0];
}

TEST(Config, ExtraSensorsAreNamedEachWithItsMountAndParts) {
  const ScenarioConfig c = fromText(kScene +
      "module:\n  extra_sensors:\n    crown: {facing: ceiling, offset_m: [0, 0, -0.05], flow: {method: pmw3901}}\n");
  ASSERT_EQ(c.module.extra_sensors.count("crown"), 1u);
  const ExtraSensorOptions& crown = c.module.extra_sensors.at("crown");
  EXPECT_EQ(crown.facing, Facing::Ceiling);
  EXPECT_EQ(crown.flow.method, FlowMethodKind::Pmw3901);
  // On a floor-facing module the crown's camera is turned half a turn about the tunnel's axis.
  const Eigen::Isometry3d T = sensorMount(Facing::Floor, crown);
  EXPECT_TRUE((Trajectory::restRotation(Facing::Floor) * T.linear()).isApprox(Trajectory::restRotation(Facing::Ceiling)));
  EXPECT_TRUE((T.linear().col(2)).isApprox(Eigen::Vector3d(0, 0, -1)));  // the module's z is down, the crown's up
  EXPECT_TRUE(T.translation().isApprox(crown.offset_m));
  const auto issues = issuesOf(kScene + "module:\n  extra_sensors:\n    crown: {facing: roof}\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:4: module.extra_sensors.crown.facing: ", 0), 0u) << issues[0];
}

TEST(Config, CompandingIsTwelveBitsIntoTheTenBitOutput) {
  EXPECT_TRUE(fromText(kScene + "module:\n  camera: {adc_companding: true}\n").module.camera.adc_companding);
  const auto issues = issuesOf(kScene + "module:\n  camera: {adc_companding: true, adc_bits: 12}\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:3: module.camera.adc_companding: expected adc_bits 10", 0), 0u) << issues[0];
}

TEST(Config, TheLensFocusAndThePartsTableAreReadWithTheirBounds) {
  const ScenarioConfig c =
      fromText(kScene + "module:\n  camera: {focus_m: 1.35, natural_vignetting: true}\n  parts: {led_mass_g: 12, lidar_lite_v3: {mass_g: 25}}\n");
  EXPECT_EQ(c.module.camera.focus_m, 1.35);
  EXPECT_TRUE(c.module.camera.natural_vignetting);
  EXPECT_EQ(c.module.parts.led_mass_g, 12);
  EXPECT_EQ(c.module.parts.lidar_lite_v3.mass_g, 25);
  EXPECT_EQ(c.module.parts.lidar_lite_v3.power_w, 0.675);  // the rest of the part keeps its default
  auto issues = issuesOf(kScene + "module:\n  camera: {focus_m: 0.01}\n");  // inside the 16 mm focal length
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:3: module.camera.focus_m: expected 0 or a distance beyond the focal length", 0), 0u)
      << issues[0];
  issues = issuesOf(kScene + "module:\n  parts:\n    px4flow: {power_w: -1}\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("s.yaml:4: module.parts.px4flow.power_w", 0), 0u) << issues[0];
}

TEST(Config, FaultsAreReadWithTheirBounds) {
  const ScenarioConfig c = fromText(kScene + "faults:\n  lidar: {dropout_rate_hz: 0.5}\n  i2c: {read_jitter_s: 0.01}\n");
  EXPECT_EQ(c.faults.lidar.dropout_rate_hz, 0.5);
  EXPECT_EQ(c.faults.i2c.read_jitter_s, 0.01);
  const auto issues = issuesOf(kScene + "faults:\n  camera: {drop_probability: 2}\n  gyro: {stuck_at: 1}\n");
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_NE(issues[0].find("faults.camera.drop_probability"), std::string::npos) << issues[0];
  EXPECT_NE(issues[1].find("faults.gyro.stuck_at: unknown key (did you mean 'stuck_at_s'?)"), std::string::npos) << issues[1];
  EXPECT_FALSE(issuesOf(kScene + "module:\n  gyro: {range_dps: 300}\n").empty());
}

TEST(Config, EveryProblemIsReportedAtOnce) {
  const auto issues = issuesOf(kScene +
                               "trajectory:\n"
                               "  speed_mps: -1\n"
                               "  facing: roof\n"
                               "module:\n"
                               "  camera:\n"
                               "    exposure_s: fast\n"
                               "  flow:\n"
                               "    px4flow: {search_size: 40}\n"
                               "bogus: 1\n");
  ASSERT_EQ(issues.size(), 5u);
  EXPECT_EQ(issues[0], "s.yaml:3: trajectory.speed_mps: expected a number > 0, got -1");
  EXPECT_EQ(issues[1], "s.yaml:4: trajectory.facing: expected one of floor, left_wall, right_wall, "
                       "ceiling, got 'roof'");
  EXPECT_EQ(issues[2], "s.yaml:7: module.camera.exposure_s: expected a number, got 'fast'");
  EXPECT_EQ(issues[3], "s.yaml:9: module.flow.px4flow.search_size: expected a number in [1, 16], got 40");
  EXPECT_EQ(issues[4], "s.yaml:10: bogus: unknown key");
}

TEST(Config, WrongShapeOfValue) {
  const auto issues = issuesOf(kScene + "module:\n  structured_light:\n    offset_m: [1, 2]\n  camera: 3\n");
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0], "s.yaml:4: module.structured_light.offset_m: expected a list of 3 numbers");
  EXPECT_EQ(issues[1], "s.yaml:5: module.camera: expected a map of keys");
}

TEST(Config, SyntaxErrorHasItsLine) {
  const auto issues = issuesOf(kScene + "trajectory:\n  speed_mps: [0.5\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].find("s.yaml:"), std::string::npos);
  EXPECT_NE(issues[0].find("YAML syntax error"), std::string::npos);
}

TEST(Config, MissingSceneFileIsReported) {
  const auto issues = issuesOf("scene: nowhere.yaml\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].find("s.yaml:1: scene: cannot read scene file"), std::string::npos);
  EXPECT_EQ(issuesOf("seed: 3\n"),
            std::vector<std::string>{"s.yaml:1: scene: missing: name a scene file (scene: path.yaml)"});
}

TEST(Config, ProblemsInTheSceneFileNameThatFile) {
  const fs::path dir = fs::temp_directory_path() / "tunnelsim_config_test";
  fs::create_directories(dir);
  std::ofstream(dir / "bad_scene.yaml") << "tunnel:\n  width_m: 4\n  hieght_m: 3\n";
  try {
    loadScenarioText("scene: bad_scene.yaml\n", "s.yaml", dir.string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].text(),
              (dir / "bad_scene.yaml").string() + ":3: tunnel.hieght_m: unknown key (did you mean 'height_m'?)");
  }
}

TEST(Config, SceneOverridesApplyOnTopOfTheFile) {
  const ScenarioConfig c = fromText(
      "scene:\n  file: ../scenes/concrete_tunnel.yaml\n  materials:\n    concrete_floor: {contrast: 0.9}\n");
  EXPECT_DOUBLE_EQ(c.scene.materials.at("concrete_floor").contrast, 0.9);
  EXPECT_DOUBLE_EQ(c.scene.materials.at("concrete_floor").albedo, 0.30);  // from the file
}

TEST(Config, ResolvedDumpLoadsBackToTheSame) {
  const ScenarioConfig c = loadScenario(test::sourcePath("configs/floor_leds.yaml"));
  const std::string once = dumpScenario(c);
  const ScenarioConfig again = loadScenarioText(once, "dump.yaml", "/");
  EXPECT_EQ(dumpScenario(again), once);
  EXPECT_NE(once.find("feature_threshold: 40"), std::string::npos);  // defaults are printed
}

}  // namespace
}  // namespace tunnelsim::sim
