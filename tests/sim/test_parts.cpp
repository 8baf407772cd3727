#include <gtest/gtest.h>

#include "sim/module/module_options.hpp"
#include "sim/run/run_output.hpp"

namespace tunnelsim::sim {
namespace {

const PartLine* line(const ModuleCost& cost, const std::string& part) {
  for (const PartLine& l : cost.parts) {
    if (l.part == part) return &l;
  }
  return nullptr;
}

TEST(Parts, TheModuleCarriesWhatItsLightsNeedAndNothingElse) {
  ModuleOptions m;
  m.lighting = LightingPreset::NoLeds;
  const ModuleCost dark = moduleCost(m);
  // PX4Flow 115 mA and Lidar Lite v3 135 mA at 5 V, the logger 0.25 W; 17 + 4 + 22 + 5 g.
  EXPECT_NEAR(dark.power_w, 0.575 + 0.675 + 0.25, 1e-12);
  EXPECT_NEAR(dark.mass_g, 48.0, 1e-12);
  EXPECT_EQ(line(dark, "led"), nullptr);
  EXPECT_EQ(line(dark, "laser"), nullptr);

  m.lighting = LightingPreset::LedsAndStructuredLight;
  m.structured_light.power_mw = 7.0;
  const ModuleCost lit = moduleCost(m);
  const PartLine* leds = line(lit, "led");
  ASSERT_NE(leds, nullptr);
  EXPECT_EQ(leds->count, 2);
  EXPECT_NEAR(leds->power_w, 2 * 1000 / 118.0, 1e-9);  // 1000 lm each at the XHP-50's 118 lm/W
  EXPECT_NEAR(leds->mass_g, 16.0, 1e-12);
  ASSERT_NE(line(lit, "laser"), nullptr);
  EXPECT_NEAR(line(lit, "laser")->power_w, 0.007 / 0.05, 1e-12);
  double power = 0, mass = 0;
  for (const PartLine& l : lit.parts) power += l.power_w, mass += l.mass_g;
  EXPECT_NEAR(lit.power_w, power, 1e-12);
  EXPECT_NEAR(lit.mass_g, mass, 1e-12);
}

TEST(Parts, AnLedsPowerFollowsItsFluxAndACustomModuleItsOwnLights) {
  ModuleOptions m;
  m.lighting = LightingPreset::Custom;
  m.leds.enabled = true;
  m.leds.flux_lm = 500;
  m.leds.offsets_m.push_back({0.04, 0, 0});  // a third LED
  m.parts.led_lm_per_electrical_w = 100;
  const ModuleCost cost = moduleCost(m);
  const PartLine* leds = line(cost, "led");
  ASSERT_NE(leds, nullptr);
  EXPECT_EQ(leds->count, 3);
  EXPECT_NEAR(leds->power_w, 15.0, 1e-12);
}

TEST(Parts, ARunsResultSaysWhatItsModuleCosts) {
  ScenarioConfig c;
  c.module.lighting = LightingPreset::Leds;
  const nlohmann::json j = resultJson(c, RunResult{});
  const ModuleCost cost = moduleCost(c.module);
  EXPECT_DOUBLE_EQ(j["module"]["power_w"].get<double>(), cost.power_w);
  EXPECT_DOUBLE_EQ(j["module"]["mass_g"].get<double>(), cost.mass_g);
  ASSERT_EQ(j["module"]["parts"].size(), cost.parts.size());
  EXPECT_EQ(j["module"]["parts"][4]["part"], "led");
  EXPECT_EQ(j["module"]["parts"][4]["count"], 2);
}

}  // namespace
}  // namespace tunnelsim::sim
