#include "sim/module/parts.hpp"

#include "sim/module/module_options.hpp"

namespace tunnelsim::sim {

namespace {

/// Adds what one flow sensor, its rangefinder and its lights cost, each line's part prefixed.
struct Bill {
  const PartsOptions& p;
  ModuleCost& cost;
  void add(std::string part, int count, double power_w, double mass_g) {
    cost.parts.push_back({std::move(part), count, power_w, mass_g});
    cost.power_w += power_w;
    cost.mass_g += mass_g;
  }
  void flowSensor(FlowMethodKind method, const std::string& prefix) {
    if (method == FlowMethodKind::Pmw3901) {
      add(prefix + "pmw3901", 1, p.pmw3901.power_w, p.pmw3901.mass_g);
    } else {
      add(prefix + "px4flow", 1, p.px4flow.power_w, p.px4flow.mass_g);
      add(prefix + "lens", 1, p.lens.power_w, p.lens.mass_g);
    }
  }
  void lights(const ModuleLights& on, const LedOptions& leds, const StructuredLightOptions& laser,
              const std::string& prefix) {
    if (on.leds) {
      const int n = static_cast<int>(leds.offsets_m.size());
      add(prefix + "led", n, n * leds.flux_lm / p.led_lm_per_electrical_w, n * p.led_mass_g);
    }
    if (on.structured_light) add(prefix + "laser", 1, laser.power_mw * 1e-3 / p.laser_wall_plug_efficiency, p.laser_mass_g);
  }
};

}  // namespace

ModuleCost moduleCost(const ModuleOptions& m) {
  ModuleCost cost;
  Bill bill{m.parts, cost};
  bill.flowSensor(m.flow.method, "");
  bill.add("lidar_lite_v3", 1, m.parts.lidar_lite_v3.power_w, m.parts.lidar_lite_v3.mass_g);
  bill.add("logger", 1, m.parts.logger.power_w, m.parts.logger.mass_g);
  bill.lights(lightsOn(m), m.leds, m.structured_light, "");
  for (const auto& [name, s] : m.extra_sensors) {
    const std::string prefix = name + ".";
    bill.flowSensor(s.flow.method, prefix);
    bill.add(prefix + "lidar_lite_v3", 1, m.parts.lidar_lite_v3.power_w, m.parts.lidar_lite_v3.mass_g);
    bill.lights(lightsOn(s.lighting, s.leds, s.structured_light), s.leds, s.structured_light, prefix);
  }
  return cost;
}

}  // namespace tunnelsim::sim
