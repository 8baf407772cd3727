#include "sim/module/parts.hpp"

#include "sim/module/module_options.hpp"

namespace tunnelsim::sim {

ModuleCost moduleCost(const ModuleOptions& m) {
  const PartsOptions& p = m.parts;
  ModuleCost cost;
  auto add = [&](std::string part, int count, double power_w, double mass_g) {
    cost.parts.push_back({std::move(part), count, power_w, mass_g});
    cost.power_w += power_w;
    cost.mass_g += mass_g;
  };
  if (m.flow.method == FlowMethodKind::Pmw3901) {
    add("pmw3901", 1, p.pmw3901.power_w, p.pmw3901.mass_g);
  } else {
    add("px4flow", 1, p.px4flow.power_w, p.px4flow.mass_g);
    add("lens", 1, p.lens.power_w, p.lens.mass_g);
  }
  add("lidar_lite_v3", 1, p.lidar_lite_v3.power_w, p.lidar_lite_v3.mass_g);
  add("logger", 1, p.logger.power_w, p.logger.mass_g);
  const ModuleLights on = lightsOn(m);
  if (on.leds) {
    const int n = static_cast<int>(m.leds.offsets_m.size());
    add("led", n, n * m.leds.flux_lm / p.led_lm_per_electrical_w, n * p.led_mass_g);
  }
  if (on.structured_light) {
    add("laser", 1, m.structured_light.power_mw * 1e-3 / p.laser_wall_plug_efficiency, p.laser_mass_g);
  }
  return cost;
}

}  // namespace tunnelsim::sim
