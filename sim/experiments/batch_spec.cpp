#include "sim/experiments/batch_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "sim/config/scenario_yaml.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

std::vector<std::pair<std::string, YAML::Node>> overrideList(const YAML::Node& map, const std::string& key,
                                                             IssueList& p) {
  std::vector<std::pair<std::string, YAML::Node>> out;
  if (!map) return out;
  if (!map.IsMap()) {
    p.add(map, key, "expected a map of key paths to values");
    return out;
  }
  for (const auto& kv : map) out.emplace_back(kv.first.as<std::string>(), kv.second);
  return out;
}

BatchAxis parseAxis(const YAML::Node& n, size_t i, IssueList& p) {
  BatchAxis axis;
  const std::string where = fmt::format("matrix[{}]", i);
  if (!n.IsMap() || !n["key"] || !n["values"]) {
    p.add(n, where, "expected {key: a.key.path (or a list of them), values: [...] or {label: value}, name: optional}");
    return axis;
  }
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (k != "key" && k != "values" && k != "name") p.add(kv.first, where + "." + k, "unknown key (expected key, values, name)");
  }
  const YAML::Node key = n["key"];
  if (key.IsSequence()) {
    for (const YAML::Node& k : key) axis.keys.push_back(k.as<std::string>());
  } else {
    axis.keys.push_back(key.as<std::string>());
  }
  std::string joined;
  for (const std::string& k : axis.keys) joined += (joined.empty() ? "" : "+") + k;
  axis.name = n["name"] ? n["name"].as<std::string>() : joined;
  const YAML::Node values = n["values"];
  if (values.IsSequence()) {
    for (const YAML::Node& v : values) {
      axis.labels.push_back(v.IsScalar() ? v.Scalar() : fmt::format("v{}", axis.values.size()));
      axis.values.push_back(v);
    }
  } else if (values.IsMap()) {
    for (const auto& kv : values) {
      axis.labels.push_back(kv.first.as<std::string>());
      axis.values.push_back(kv.second);
    }
  }
  if (axis.values.empty()) p.add(values, where + ".values", "expected a non-empty list or map of values");
  if (axis.keys.size() > 1) {
    for (size_t v = 0; v < axis.values.size(); ++v) {
      if (!axis.values[v].IsSequence() || axis.values[v].size() != axis.keys.size()) {
        p.add(axis.values[v], fmt::format("{}.values.{}", where, axis.labels[v]),
              fmt::format("expected a list of {} values, one per key", axis.keys.size()));
      }
    }
  }
  return axis;
}

/// A dotted key path's keys.
std::vector<std::string> keyParts(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  return parts;
}

/// Sets a dotted key path in a YAML tree, making maps on the way. A scenario's `scene: file`
/// becomes `scene: {file: ...}` so that scene keys can be overridden.
void setPath(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::vector<std::string> parts = keyParts(path);
  if (parts.size() > 1 && parts[0] == "scene" && root["scene"] && root["scene"].IsScalar()) {
    YAML::Node scene(YAML::NodeType::Map);
    scene["file"] = root["scene"].Scalar();
    root["scene"] = scene;
  }
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = YAML::Clone(value);
}

uint64_t fnv1a(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string slug(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  return out;
}

}  // namespace

std::string yamlText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

static BatchSpec loadBatchUnchecked(const std::string& path) {
  IssueList p{path, {}};
  const YAML::Node root = loadYamlFile(path, "batch file");
  BatchSpec spec;
  spec.file = path;
  if (!root.IsMap()) throw ConfigError({{path, 1, "", "expected a map of batch keys"}});
  p.unknownKeys(root, {"base", "matrix", "variants", "overrides", "table", "reference", "report"}, "");
  const fs::path dir = fs::path(path).parent_path();
  if (!root["base"] || !root["base"].IsScalar()) {
    p.add(root, "base", "missing: name the base scenario (base: scenario.yaml)");
  } else {
    spec.base_file = (dir / root["base"].as<std::string>()).lexically_normal().string();
    try {
      spec.base = loadYamlFile(spec.base_file, "base scenario");
    } catch (const ConfigError&) {
      p.add(root["base"], "base", fmt::format("cannot read base scenario '{}'", spec.base_file));
    }
  }
  const YAML::Node matrix = root["matrix"];
  if (matrix && !matrix.IsSequence()) p.add(matrix, "matrix", "expected a list of axes");
  if (matrix && matrix.IsSequence()) {
    for (size_t i = 0; i < matrix.size(); ++i) spec.axes.push_back(parseAxis(matrix[i], i, p));
  }
  const std::vector<std::pair<std::string, YAML::Node>> common = overrideList(root["overrides"], "overrides", p);
  if (const YAML::Node variants = root["variants"]) {
    if (!variants.IsMap()) p.add(variants, "variants", "expected a map of named override sets");
    else
      for (const auto& kv : variants) {
        BatchVariant v{kv.first.as<std::string>(), overrideList(kv.second, "variants." + kv.first.as<std::string>(), p)};
        spec.variants.push_back(v);
      }
  }
  if (spec.variants.empty()) spec.variants.push_back({"", {}});
  for (BatchVariant& v : spec.variants) v.overrides.insert(v.overrides.begin(), common.begin(), common.end());
  std::set<std::string> names;
  for (const BatchAxis& a : spec.axes) names.insert(a.name);
  if (const YAML::Node table = root["table"]) {
    spec.table_rows = table["rows"] ? table["rows"].as<std::string>() : "";
    spec.table_columns = table["columns"] ? table["columns"].as<std::string>() : "";
    if (table["value"]) spec.table_value = table["value"].as<std::string>();
    if (spec.table_value != "distance_m" && spec.table_value != "error_m") {
      p.add(table["value"], "table.value", fmt::format("expected distance_m or error_m, got '{}'", spec.table_value));
    }
    for (const std::string& axis : {spec.table_rows, spec.table_columns}) {
      if (!names.count(axis)) p.add(table, "table", fmt::format("'{}' is not the name of a matrix axis", axis));
    }
  }
  if (const YAML::Node report = root["report"]) {
    std::vector<std::string> axes;
    if (report.IsMap()) p.unknownKeys(report, {"algorithm"}, "report");
    const YAML::Node algorithm = report.IsMap() ? report["algorithm"] : YAML::Node();
    if (algorithm && algorithm.IsSequence()) {
      for (const YAML::Node& a : algorithm) {
        axes.push_back(a.as<std::string>());
        if (!names.count(axes.back())) p.add(a, "report.algorithm", fmt::format("'{}' is not the name of a matrix axis", axes.back()));
      }
    } else if (!report.IsMap() || (algorithm && !algorithm.IsNull())) {
      p.add(report, "report", "expected {algorithm: [matrix axis names]}");
    }
    spec.report_algorithm_axes = axes;
  }
  if (const YAML::Node ref = root["reference"]) {
    BatchReference r;
    r.file = ref["file"] ? (dir / ref["file"].as<std::string>()).lexically_normal().string() : "";
    if (ref["estimator"]) r.estimator = ref["estimator"].as<std::string>();
    try {
      const YAML::Node file = loadYamlFile(r.file, "reference file");
      if (file["ground_truth_m"]) r.ground_truth_m = file["ground_truth_m"].as<double>();
      const YAML::Node cells = file["cells"];
      for (const auto& row : cells)
        for (const auto& col : row.second) r.cells[row.first.as<std::string>()][col.first.as<std::string>()] = col.second.as<double>();
      spec.reference = r;
    } catch (const YAML::Exception& e) {
      p.add(ref, "reference", fmt::format("cannot read reference cells from '{}': {}", r.file, e.what()));
    } catch (const ConfigError& e) {
      p.add(ref, "reference", fmt::format("cannot read reference cells from '{}': {}", r.file, e.issues().front().message));
    }
  }
  if (!p.issues.empty()) throw ConfigError(p.issues);
  return spec;
}

std::vector<BatchRun> expandBatch(const BatchSpec& spec) {
  std::vector<BatchRun> runs;
  size_t combos = 1;
  for (const BatchAxis& a : spec.axes) combos *= a.values.size();
  for (const BatchVariant& variant : spec.variants) {
    for (size_t c = 0; c < combos; ++c) {
      BatchRun run;
      run.index = runs.size();
      run.overrides = variant.overrides;
      std::vector<std::string> parts;
      if (!variant.name.empty()) {
        run.labels["variant"] = variant.name;
        parts.push_back(variant.name);
      }
      size_t rest = c;
      std::vector<size_t> pick(spec.axes.size());
      for (size_t a = spec.axes.size(); a-- > 0;) {  // the last axis varies fastest
        pick[a] = rest % spec.axes[a].values.size();
        rest /= spec.axes[a].values.size();
      }
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        const BatchAxis& axis = spec.axes[a];
        run.labels[axis.name] = axis.labels[pick[a]];
        const YAML::Node& value = axis.values[pick[a]];
        if (axis.keys.size() == 1) {
          run.overrides.emplace_back(axis.keys[0], value);
        } else {
          for (size_t k = 0; k < axis.keys.size(); ++k) run.overrides.emplace_back(axis.keys[k], value[k]);
        }
        parts.push_back(slug(axis.labels[pick[a]]));
      }
      // The id hashes only this run's own overrides, so editing other runs leaves it alone.
      std::vector<std::string> canonical;
      for (const auto& [key, value] : run.overrides) canonical.push_back(key + "=" + yamlText(value));
      std::sort(canonical.begin(), canonical.end());
      std::string joined;
      for (const std::string& s : canonical) joined += s + ";";
      std::string readable;
      for (const std::string& s : parts) readable += (readable.empty() ? "" : "-") + s;
      run.id = fmt::format("{}{}{:08x}", readable, readable.empty() ? "" : "-", fnv1a(joined) & 0xffffffffu);
      runs.push_back(run);
    }
  }
  return runs;
}

std::string runScenarioText(const BatchSpec& spec, const BatchRun& run) {
  YAML::Node root = YAML::Clone(spec.base);
  for (const auto& [key, value] : run.overrides) setPath(root, key, value);
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

namespace {

/// The node at a dotted key path under `node`, or an invalid one; creates nothing.
YAML::Node nodeAtPath(const YAML::Node& node, const std::string& path) {
  YAML::Node at = node;  // shares it; reset() rebinds, and reads through a const node create nothing
  for (const std::string& part : keyParts(path)) {
    const YAML::Node& here = at;
    if (!here.IsMap() || !here[part]) return YAML::Node(YAML::NodeType::Undefined);
    at.reset(here[part]);
  }
  return at;
}

/// A run's scenario is generated text whose lines are nobody's, so an issue found in it is put
/// where its value came from: the batch file at the override that set it (the last that covers
/// the key, as in the scenario), else the base scenario at its own line.
ConfigIssue atOrigin(const BatchSpec& spec, const BatchRun& run, ConfigIssue issue) {
  std::string file;
  YAML::Mark mark = YAML::Mark::null_mark();
  for (const auto& [key, value] : run.overrides) {
    if (issue.key != key && issue.key.rfind(key + ".", 0) != 0) continue;
    const YAML::Node inside = issue.key == key ? value : nodeAtPath(value, issue.key.substr(key.size() + 1));
    file = spec.file;
    mark = (inside.IsDefined() ? inside : value).Mark();
  }
  if (const YAML::Node in_base = nodeAtPath(spec.base, issue.key);
      file.empty() && !issue.key.empty() && in_base.IsDefined()) {
    file = spec.base_file;
    mark = in_base.Mark();
  }
  if (!file.empty()) issue.file = fmt::format("{} (run {})", file, run.id);
  issue.line = mark.is_null() ? 0 : mark.line + 1;
  return issue;
}

}  // namespace

ScenarioConfig loadRunConfig(const BatchSpec& spec, const BatchRun& run) {
  const std::string source = fmt::format("{} (run {})", spec.file, run.id);
  try {
    return loadScenarioText(runScenarioText(spec, run), source, fs::path(spec.base_file).parent_path().string());
  } catch (const ConfigError& e) {
    std::vector<ConfigIssue> issues;
    for (const ConfigIssue& issue : e.issues()) issues.push_back(issue.file == source ? atOrigin(spec, run, issue) : issue);
    throw ConfigError(issues);
  }
}

const BatchAxis* findAxis(const BatchSpec& spec, const std::string& name) {
  for (const BatchAxis& a : spec.axes)
    if (a.name == name) return &a;
  return nullptr;
}

BatchSpec loadBatch(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadBatchUnchecked(path); });
}

}  // namespace tunnelsim::sim
