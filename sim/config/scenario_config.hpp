#pragma once
// Everything a run is made of: the seed, the scene, the motion, the module, the estimators
// run on its log and the faults thrown at it. sim/config/scenario_yaml.hpp reads and writes it.

#include <cstdint>
#include <string>

#include "estimator/estimators.hpp"
#include "render/scene.hpp"
#include "sim/module/faults.hpp"
#include "sim/module/module_options.hpp"
#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

using EstimatorsOptions = estimator::EstimatorsOptions;

struct ScenarioConfig {
  uint64_t seed = 1;                  ///< scenario seed; every random stream derives from it
  std::string scene_file;             ///< where the scene came from (for the record)
  render::SceneOptions scene;         ///< tunnel and materials
  TrajectoryOptions trajectory;       ///< ground-truth motion
  ModuleOptions module;               ///< the measuring module
  EstimatorsOptions estimators;       ///< algorithms run on the log
  FaultOptions faults;                ///< sensor and bus faults (none by default)
};

}  // namespace tunnelsim::sim
