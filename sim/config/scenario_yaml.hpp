#pragma once
// Scenario configuration: YAML in (every problem reported at once), resolved YAML out.

#include <string>

#include "sim/config/binder.hpp"
#include "sim/config/scenario_config.hpp"

namespace tunnelsim::sim {

/// Loads a scenario file and the scene file it names (relative paths are relative to the file
/// that names them); throws ConfigError listing every problem found.
ScenarioConfig loadScenario(const std::string& path);
/// Same, from YAML text; `source` names it in messages and `base_dir` resolves relative paths.
ScenarioConfig loadScenarioText(const std::string& text, const std::string& source,
                                const std::string& base_dir);

/// Loads a scene file alone (as a scenario's `scene:` names it); throws ConfigError.
render::SceneOptions loadSceneOptions(const std::string& path);

/// The resolved configuration, every default included, as YAML that loads back to the same.
std::string dumpScenario(const ScenarioConfig& config);

/// An `estimators:` block (as a scenario has it) read over `options`: the keys it names
/// replace theirs, the rest stand; an external estimator without a working folder runs in source's. Throws ConfigError naming `source`, the line and the key.
void readEstimators(const YAML::Node& block, const std::string& source, EstimatorsOptions& options);
/// The estimators' options of a file: a scenario's, or a file holding only an `estimators:`
/// block (a tune's best.yaml). Throws ConfigError.
EstimatorsOptions loadEstimators(const std::string& path);
/// The options as an `estimators:` block, every default included.
YAML::Node estimatorsYaml(const EstimatorsOptions& options);

}  // namespace tunnelsim::sim
