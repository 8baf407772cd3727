#include "sim/experiments/check.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "sim/config/binder.hpp"
#include "sim/experiments/fit.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

const std::vector<std::string>& checkMetrics() {
  static const std::vector<std::string> metrics = {"abs_error_pct", "error_pct", "error_m", "distance_m",
                                                   "rmse_m", "mean_quality", "valid_readout_fraction",
                                                   "reference_error_m", "reference_order"};
  return metrics;
}

namespace {
/// Metrics that compare the batch's table with its reference.
bool isReferenceMetric(const std::string& metric) {
  return metric == "reference_error_m" || metric == "reference_order";
}
}  // namespace

static CheckSuite loadCheckSuiteUnchecked(const std::string& path) {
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
      if (c["per_cell"]) spec.per_cell = c["per_cell"].as<bool>();
      if (c["ordering_margin_m"]) spec.ordering_margin_m = c["ordering_margin_m"].as<double>();
    } catch (const YAML::Exception&) {
      issue(c, where, "expected {name, where: {axis: label}, estimator, metric, min and/or max, per_cell, ordering_margin_m}");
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
  for (size_t i = 0; i < suite.checks.size(); ++i) {
    const std::string& m = suite.checks[i].metric;
    if (isReferenceMetric(m) && (!suite.batch.reference || suite.batch.table_rows.empty())) {
      issue(checks[i], fmt::format("checks[{}].metric", i), "needs a batch with a table and a reference");
    }
    if (suite.checks[i].per_cell && m != "reference_error_m")
      issue(checks[i], fmt::format("checks[{}].per_cell", i), "only for metric reference_error_m");
  }
  if (!issues.empty()) throw ConfigError(issues);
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

/// The reference's cells present in the batch's table, with their simulated means over the runs
/// that match the check's `where`.
std::vector<FitCell> referenceCells(const BatchSpec& b, const std::map<std::string, nlohmann::json>& runs,
                                    const CheckSpec& c) {
  std::vector<FitCell> cells;
  for (const auto& [row, columns] : b.reference->cells) {
    for (const auto& [col, reference] : columns) {
      auto excluded = [&](const std::string& axis, const std::string& label) {
        const auto it = c.where.find(axis);
        return it != c.where.end() && it->second != label;
      };
      if (excluded(b.table_rows, row) || excluded(b.table_columns, col)) continue;
      std::map<std::string, std::string> labels = c.where;
      labels[b.table_rows] = row;
      labels[b.table_columns] = col;
      const CellValues v = cellValues(b, runs, labels, c.estimator);
      if (v.values_m.empty() && v.failed == 0) continue;  // not in this batch
      cells.push_back({row, col, reference, v.mean(), v.spread(), v.values_m.size(), v.failed});
    }
  }
  return cells;
}

CheckOutcome bounded(const CheckSpec& c, const std::string& name, double value, size_t runs, const std::string& what) {
  CheckOutcome o{name, false, value, runs, ""};
  const bool low = c.min && value < *c.min, high = c.max && value > *c.max;
  o.passed = !low && !high;
  o.message = fmt::format("{} = {:.4g} over {} run(s); bounds [{}, {}]", what, value, runs,
                          c.min ? fmt::format("{}", *c.min) : "-inf", c.max ? fmt::format("{}", *c.max) : "inf");
  return o;
}

/// reference_error_m and reference_order: checks of the table against the field.
std::vector<CheckOutcome> referenceChecks(const CheckSuite& suite, const std::map<std::string, nlohmann::json>& runs,
                                          const CheckSpec& c) {
  const std::vector<FitCell> cells = referenceCells(suite.batch, runs, c);
  size_t run_count = 0;
  int failed = 0;
  for (const FitCell& cell : cells) {
    run_count += cell.runs;
    failed += cell.failed;
  }
  if (failed > 0 || cells.empty()) {
    return {{c.name, false, 0, run_count, failed ? fmt::format("{} matching run(s) failed", failed) : "no run matches"}};
  }
  if (c.metric == "reference_order") {
    const std::vector<std::string> wrong = orderingViolations(cells, c.ordering_margin_m);
    CheckOutcome o = bounded(c, c.name, double(wrong.size()), run_count, "cell pairs out of the field's order");
    for (const std::string& w : wrong) o.message += "; " + w;
    return {o};
  }
  std::vector<CheckOutcome> out;
  if (c.per_cell) {
    for (const FitCell& cell : cells) {
      out.push_back(bounded(c, fmt::format("{}[{}/{}]", c.name, cell.row, cell.column), cell.residual(), cell.runs,
                            fmt::format("{} {:.2f} m (± {:.2f}) − field {:.2f} m", c.estimator, cell.simulated_m,
                                        cell.spread_m, cell.reference_m)));
    }
    return out;
  }
  double sum = 0;
  for (const FitCell& cell : cells) sum += cell.residual();
  return {bounded(c, c.name, sum / cells.size(), run_count, "mean of the cells' simulated − field (m)")};
}

}  // namespace

std::vector<CheckOutcome> evaluateChecks(const CheckSuite& suite, const std::map<std::string, nlohmann::json>& runs) {
  std::vector<CheckOutcome> out;
  for (const CheckSpec& c : suite.checks) {
    if (isReferenceMetric(c.metric)) {
      for (CheckOutcome& o : referenceChecks(suite, runs, c)) out.push_back(o);
      continue;
    }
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
      o = bounded(c, c.name, sum / o.runs, o.runs, fmt::format("{} {}", c.estimator, c.metric));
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

CheckSuite loadCheckSuite(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadCheckSuiteUnchecked(path); });
}

}  // namespace tunnelsim::sim
