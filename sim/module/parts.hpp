#pragma once
// What the module's parts cost the vehicle: electrical power and mass, each part's value with
// its source (a datasheet, or marked an estimate), and the module's total for its options.

#include <string>
#include <vector>

namespace tunnelsim::sim {

struct ModuleOptions;

/// A part that draws a fixed power whenever the module runs.
struct PartCost {
  double power_w = 0;
  double mass_g = 0;
};

/// The parts table (`module.parts`). Each default's source is in its key's doc
/// (sim/config/module_keys.cpp, docs/configuration.md).
struct PartsOptions {
  PartCost px4flow{0.575, 17.0};        ///< the PX4Flow board (camera, STM32F4, gyro), lens apart
  PartCost lens{0.0, 4.0};              ///< an M12 lens with its holder's share
  PartCost pmw3901{0.03, 2.0};          ///< a PMW3901 breakout board, its lens in the chip's package
  PartCost lidar_lite_v3{0.675, 22.0};  ///< Garmin Lidar Lite v3, ranging continuously
  PartCost logger{0.25, 5.0};           ///< the Teensy that reads the sensors, with its accelerometer
  double led_lm_per_electrical_w = 118.0;  ///< an LED's luminous flux per electrical watt at its drive
  double led_mass_g = 8.0;               ///< an LED on its star, with its share of the heat sink
  double laser_wall_plug_efficiency = 0.05;  ///< optical watts out per electrical watt in, with its driver
  double laser_mass_g = 3.0;             ///< the laser module with its diffractive element
};

/// One line of a module's bill: a part, how many, and what they cost together.
struct PartLine {
  std::string part;
  int count = 1;
  double power_w = 0;
  double mass_g = 0;
};

struct ModuleCost {
  double power_w = 0;
  double mass_g = 0;
  std::vector<PartLine> parts;
};

/// The parts a module with these options carries, lit as its lighting preset says (a light
/// that is off is not carried: a module built for that condition).
ModuleCost moduleCost(const ModuleOptions& module);

}  // namespace tunnelsim::sim
