#include "sim/config/scenario_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <tuple>
#include <fstream>
#include <sstream>

#include "estimator/flown_path.hpp"
#include "sim/config/keys.hpp"
#include "sim/world/recorded_trajectory.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({{source, e.mark.line + 1, "", "YAML syntax error: " + e.msg}});
  }
}

std::string readText(const std::string& path, const std::string& named_by) {
  std::ifstream in(path);
  if (!in) throw ConfigError({{named_by.empty() ? path : named_by, 0, "", fmt::format("cannot read '{}'", path)}});
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Reads a scene file into `scene`; problems go to `issues`.
void loadSceneFile(const std::string& path, render::SceneOptions& scene, std::vector<ConfigIssue>* issues) {
  try {
    const YAML::Node root = parse(readText(path, ""), path);
    if (!root.IsMap()) {
      issues->push_back({path, 1, "", "expected a map of scene keys"});
      return;
    }
    Binder sb = Binder::reader(root, path, "", issues);
    bind(sb, scene);
    sb.finish();
    if (!scene.mesh.file.empty() && fs::path(scene.mesh.file).is_relative()) {
      scene.mesh.file = (fs::path(path).parent_path() / scene.mesh.file).lexically_normal().string();
    }
  } catch (const ConfigError& e) {
    issues->insert(issues->end(), e.issues().begin(), e.issues().end());
  }
}

/// `scene:` is a file name, a map with `file:` and overrides of that file's values, or a
/// whole scene written inline (as `tunnelsim config` prints it).
void bindScene(Binder& b, ScenarioConfig& c, const std::string& base_dir, std::vector<ConfigIssue>* issues) {
  YAML::Node scene = b.raw("scene");
  if (!scene) {
    b.issue(scene, "scene", "missing: name a scene file (scene: path.yaml)");
    return;
  }
  const bool names_file = scene.IsScalar() || (scene.IsMap() && scene["file"]);
  if (names_file) {
    const YAML::Node file_node = scene.IsScalar() ? scene : scene["file"];
    if (!file_node.IsScalar()) {
      b.issue(file_node, "scene.file", "expected a file name");
      return;
    }
    const fs::path file = file_node.as<std::string>();
    const std::string path = (file.is_absolute() ? file : fs::path(base_dir) / file).lexically_normal().string();
    if (std::error_code ec; !fs::is_regular_file(path, ec)) {  // ec: a path the OS refuses is just unreadable
      b.issue(file_node, scene.IsScalar() ? "scene" : "scene.file", fmt::format("cannot read scene file '{}'", path));
      return;
    }
    c.scene_file = path;
    loadSceneFile(path, c.scene, issues);
  } else if (!scene.IsMap()) {
    b.issue(scene, "scene", "expected a file name, or a map of scene keys");
    return;
  }
  if (scene.IsMap()) {
    Binder ob = Binder::reader(scene, b.file(), "scene", issues);
    std::string ignored;
    ob.field("file", ignored);
    bind(ob, c.scene);
    ob.finish();
  }
}

/// An external estimator with no working folder runs in the folder of the file that named it.
void resolveWorkingDirs(EstimatorsOptions& options, const std::string& base_dir) {
  for (auto& [name, external] : options.external) {
    if (external.working_dir.empty()) external.working_dir = fs::absolute(base_dir.empty() ? "." : base_dir).lexically_normal().string();
  }
}

/// carrier recorded: the log's path, read now so that a bad log is a config error at its key;
/// distance_m becomes the path's travel along the tunnel.
void loadRecordedPath(Binder& b, TrajectoryOptions& t, const std::string& base_dir) {
  if (t.carrier != Carrier::Recorded) return;
  const YAML::Node trajectory = b.raw("trajectory");
  const YAML::Node node = trajectory && trajectory.IsMap() ? trajectory["log"] : YAML::Node();
  if (t.log.empty()) {
    b.issue(node ? node : trajectory, "trajectory.log", "expected a PX4 ULog or ArduPilot DataFlash log with carrier: recorded");
    return;
  }
  if (fs::path(t.log).is_relative()) t.log = (fs::path(base_dir) / t.log).lexically_normal().string();
  try {
    auto path = std::make_shared<const estimator::FlownPath>(estimator::readFlownPathFile(t.log));
    const RecordedTrajectory flown(*path, t.facing, t.log_heading, Eigen::Vector3d::Zero());
    t.distance_m = std::max(0.0, flown.alongTrack(flown.duration_s()));
    t.recorded = std::move(path);
  } catch (const std::exception& e) {  // LogError, or a path whose positions and attitudes never overlap
    b.issue(node, "trajectory.log", e.what());
  }
}

}  // namespace

void bind(Binder& b, ScenarioConfig& c) {
  b.doc("scenario seed; every random stream derives from it").field("seed", c.seed);
  b.doc("ground-truth motion").section("trajectory", c.trajectory);
  b.doc("the measuring module").section("module", c.module);
  b.doc("algorithms run on the log").section("estimators", c.estimators);
  b.doc("sensor and bus faults (none by default)").section("faults", c.faults);
}

static ScenarioConfig loadScenarioTextUnchecked(const std::string& text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = parse(text, source);
  if (!root.IsMap()) throw ConfigError({{source, 1, "", "expected a map of scenario keys"}});
  std::vector<ConfigIssue> issues;
  ScenarioConfig c;
  Binder b = Binder::reader(root, source, "", &issues);
  bindScene(b, c, base_dir, &issues);
  bind(b, c);
  b.finish();
  resolveWorkingDirs(c.estimators, base_dir);
  loadRecordedPath(b, c.trajectory, base_dir);
  if (!issues.empty()) {
    std::stable_sort(issues.begin(), issues.end(), [](const ConfigIssue& x, const ConfigIssue& y) {
      return std::tie(x.file, x.line) < std::tie(y.file, y.line);
    });
    throw ConfigError(issues);
  }
  return c;
}

static render::SceneOptions loadSceneOptionsUnchecked(const std::string& path) {
  std::vector<ConfigIssue> issues;
  render::SceneOptions scene;
  if (std::error_code ec; !fs::is_regular_file(path, ec)) throw ConfigError({{path, 0, "", "cannot read scene file"}});
  loadSceneFile(path, scene, &issues);
  if (!issues.empty()) throw ConfigError(issues);
  return scene;
}

ScenarioConfig loadScenario(const std::string& path) {
  const std::string text = readText(path, "");
  return loadScenarioText(text, path, fs::path(path).parent_path().string());
}

void readEstimators(const YAML::Node& block, const std::string& source, EstimatorsOptions& options) {
  std::vector<ConfigIssue> issues;
  if (!block.IsMap()) throw ConfigError({{source, block.Mark().line + 1, "estimators", "expected a map of estimator sections"}});
  Binder b = Binder::reader(block, source, "estimators", &issues);
  bind(b, options);
  b.finish();
  if (!issues.empty()) throw ConfigError(issues);
  resolveWorkingDirs(options, fs::path(source).parent_path().string());
}

EstimatorsOptions loadEstimators(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "estimators file");
  if (root.IsMap() && root["scene"]) return loadScenario(path).estimators;
  if (!root.IsMap() || !root["estimators"]) {
    throw ConfigError({{path, 1, "estimators", "expected a scenario, or a file with an estimators: block (a best.yaml)"}});
  }
  IssueList p{path, {}};
  p.unknownKeys(root, {"estimators"}, "");
  if (!p.issues.empty()) throw ConfigError(p.issues);
  EstimatorsOptions options;
  readEstimators(root["estimators"], path, options);
  return options;
}

YAML::Node estimatorsYaml(const EstimatorsOptions& options) {
  EstimatorsOptions copy = options;
  YAML::Node out(YAML::NodeType::Map);
  Binder w = Binder::writer(out);
  bind(w, copy);
  return out;
}

std::string dumpScenario(const ScenarioConfig& config) {
  ScenarioConfig copy = config;
  YAML::Node root(YAML::NodeType::Map);
  Binder w = Binder::writer(root);
  bind(w, copy);
  YAML::Node scene(YAML::NodeType::Map);
  Binder sw = Binder::writer(scene);
  bind(sw, copy.scene);
  root["scene"] = scene;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

ScenarioConfig loadScenarioText(const std::string& text, const std::string& source, const std::string& base_dir) {
  return reportingYamlShape(source, [&] { return loadScenarioTextUnchecked(text, source, base_dir); });
}

render::SceneOptions loadSceneOptions(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadSceneOptionsUnchecked(path); });
}

}  // namespace tunnelsim::sim
