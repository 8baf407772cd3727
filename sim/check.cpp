#include "sim/check.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "sim/config_binder.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

const std::vector<std::string>& checkMetrics() {
  static const std::vector<std::string> metrics = {"abs_error_pct", "error_pct", "error_m", "distance_m",
                                                   "rmse_m", "mean_quality", "valid_readout_fraction"};
  return metrics;
}

CheckSuite loadCheckSuite(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "check suite");
  std::vector<ConfigIssue> issues;
  auto issue = [&](const YAML::Node& at, const std::string& key, const std::string& message) {
    issues.push_back({path, at && at.Mark().line >= 0 ? at.Mark().line + 1 : 0, key, message});
  };
  CheckSuite suite;
  suite.file = path;
  if (!root["batch"] || !root["batch"].IsScalar()) issue(root, "batch", "missing: name the batch file to run");
  const YAML::Node checks = root["checks"];
  if (!checks || !checks.IsSequence() || checks.size() == 0) issue(checks ? checks : root, "checks", "expected a non-empty list of checks");
  for (size_t i = 0; checks && checks.IsSequence() && i < checks.size(); ++i) {
    const YAML::Node c = checks[i];
    const std::string where = fmt::format("checks[{}]", i);
    CheckSpec spec;
    try {
      spec.name = c["name"] ? c["name"].as<std::string>() : where;
      if (c["where"]) for (const auto& kv : c["where"]) spec.where[kv.first.as<std::string>()] = kv.second.as<std::string>();
      if (c["estimator"]) spec.estimator = c["estimator"].as<std::string>();
      if (c["metric"]) spec.metric = c["metric"].as<std::string>();
      if (c["min"]) spec.min = c["min"].as<double>();
      if (c["max"]) spec.max = c["max"].as<double>();
    } catch (const YAML::Exception&) {
      issue(c, where, "expected {name, where: {axis: label}, estimator, metric, min and/or max}");
      continue;
    }
    const auto& metrics = checkMetrics();
    if (std::find(metrics.begin(), metrics.end(), spec.metric) == metrics.end()) {
      issue(c["metric"], where + ".metric", fmt::format("unknown metric '{}'", spec.metric));
    }
    if (!spec.min && !spec.max) issue(c, where, "give a min, a max or both");
    suite.checks.push_back(spec);
  }
  if (!issues.empty()) throw ConfigError(issues);
  suite.batch = loadBatch((fs::path(path).parent_path() / root["batch"].as<std::string>()).lexically_normal().string());
  return suite;
}

namespace {

std::optional<double> metricOf(const nlohmann::json& result, const CheckSpec& c) {
  if (c.metric == "mean_quality" || c.metric == "valid_readout_fraction") return result["flow"][c.metric].get<double>();
  if (!result["estimators"].contains(c.estimator)) return std::nullopt;
  const nlohmann::json& e = result["estimators"][c.estimator];
  if (c.metric == "abs_error_pct") return std::abs(e["error_pct"].get<double>());
  return e[c.metric].get<double>();
}

}  // namespace

std::vector<CheckOutcome> evaluateChecks(const CheckSuite& suite, const std::map<std::string, nlohmann::json>& runs) {
  std::vector<CheckOutcome> out;
  for (const CheckSpec& c : suite.checks) {
    CheckOutcome o;
    o.name = c.name;
    double sum = 0;
    size_t failed = 0;
    for (const auto& [id, j] : runs) {
      const nlohmann::json labels = j.value("labels", nlohmann::json::object());
      const bool matches = std::all_of(c.where.begin(), c.where.end(),
                                       [&](const auto& kv) { return labels.value(kv.first, "") == kv.second; });
      if (!matches) continue;
      if (j.value("status", "") != "ok") {
        ++failed;
        continue;
      }
      if (const auto v = metricOf(j["result"], c)) {
        sum += *v;
        ++o.runs;
      }
    }
    if (failed > 0) {
      o.message = fmt::format("{} matching run(s) failed", failed);
    } else if (o.runs == 0) {
      o.message = "no run matches";
    } else {
      o.value = sum / o.runs;
      const bool low = c.min && o.value < *c.min, high = c.max && o.value > *c.max;
      o.passed = !low && !high;
      o.message = fmt::format("{} {} = {:.4g} over {} run(s); bounds [{}, {}]", c.estimator, c.metric, o.value, o.runs,
                              c.min ? fmt::format("{}", *c.min) : "-inf", c.max ? fmt::format("{}", *c.max) : "inf");
    }
    out.push_back(o);
  }
  return out;
}

std::string junitXml(const CheckSuite& suite, const std::vector<CheckOutcome>& outcomes) {
  auto escape = [](const std::string& s) {
    std::string r;
    for (char ch : s) {
      switch (ch) {
        case '&': r += "&amp;"; break;
        case '<': r += "&lt;"; break;
        case '>': r += "&gt;"; break;
        case '"': r += "&quot;"; break;
        default: r += ch;
      }
    }
    return r;
  };
  const size_t failures = std::count_if(outcomes.begin(), outcomes.end(), [](const CheckOutcome& o) { return !o.passed; });
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format("<testsuite name=\"{}\" tests=\"{}\" failures=\"{}\">\n", escape(suite.file), outcomes.size(), failures);
  for (const CheckOutcome& o : outcomes) {
    xml += fmt::format("  <testcase classname=\"tunnelsim.check\" name=\"{}\">\n", escape(o.name));
    if (!o.passed) xml += fmt::format("    <failure message=\"{}\"/>\n", escape(o.message));
    xml += fmt::format("    <system-out>{}</system-out>\n  </testcase>\n", escape(o.message));
  }
  xml += "</testsuite>\n";
  return xml;
}

}  // namespace tunnelsim::sim
