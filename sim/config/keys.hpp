#pragma once
// Every option as YAML keys: one `bind` per options struct (sim/config/binder.hpp), in files by
// layer: scene_keys (the tunnel), world_keys (the motion), module_keys (the module and its
// faults), estimator_keys (the algorithms). These are the top-level ones.

#include "sim/config/binder.hpp"
#include "sim/config/scenario_config.hpp"

namespace tunnelsim::sim {

void bind(Binder& b, ScenarioConfig& c);
void bind(Binder& b, render::SceneOptions& s);
void bind(Binder& b, TrajectoryOptions& t);
void bind(Binder& b, ModuleOptions& m);
void bind(Binder& b, FaultOptions& f);
void bind(Binder& b, EstimatorsOptions& e);

/// The names of the surfaces a camera faces, and of the lighting presets, as keys spell them.
const std::vector<std::pair<std::string, Facing>>& facingNames();
const std::vector<std::pair<std::string, LightingPreset>>& lightingNames();

}  // namespace tunnelsim::sim
