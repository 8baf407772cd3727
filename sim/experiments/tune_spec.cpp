// The tune file and the stored runs it tunes on.

#include "sim/experiments/tune.hpp"
#include "sim/run/run_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "estimator/autopilot_log.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/config/scenario_yaml.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

// ---- the tune file -----------------------------------------------------------------------

namespace {

constexpr size_t kMaxGrid = 10000;

/// A number as a YAML scalar that reads back to the same double.
std::string scalar(double v) { return fmt::format("{}", v); }


/// Values between min and max, evenly in value or in log(value).
std::vector<std::string> spacedValues(double min, double max, int n, bool log) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    const double f = n > 1 ? double(i) / (n - 1) : 0.5;
    out.push_back(scalar(log ? std::exp(std::log(min) + f * (std::log(max) - std::log(min))) : min + f * (max - min)));
  }
  return out;
}

/// `known`: the estimator's options; an external estimator's are those it is given (the start).
TuneParameter parseParameter(const YAML::Node& node, size_t index, const YAML::Node& known, bool external, IssueList& p) {
  const std::string where = fmt::format("parameters[{}]", index);
  TuneParameter t;
  if (!node.IsMap()) {
    p.add(node, where, "expected a map: {key: ..., grid: [...]} or {key: ..., min: ..., max: ...}");
    return t;
  }
  p.unknownKeys(node, {"key", "grid", "min", "max", "log"}, where);
  if (!node["key"] || !node["key"].IsScalar()) {
    p.add(node, where + ".key", "missing: name an option of the estimator");
    return t;
  }
  t.key = node["key"].as<std::string>();
  if (!known[t.key]) {
    std::string list;
    for (const auto& kv : known) list += (list.empty() ? "" : ", ") + kv.first.as<std::string>();
    p.add(node["key"], where + ".key",
          fmt::format("'{}' is not an option of this estimator (its options: {}){}", t.key, list,
                      external ? "; an external estimator is tuned from the options its entry gives it" : ""));
  }
  t.continuous = node["min"] || node["max"];
  if (t.continuous) {
    try {
      t.min = node["min"].as<double>();
      t.max = node["max"].as<double>();
      t.log = node["log"] && node["log"].as<bool>();
    } catch (const YAML::Exception&) {
      p.add(node, where, "expected numbers for both min and max (and true or false for log)");
      return t;
    }
    if (!(t.min < t.max) || (t.log && t.min <= 0)) {
      p.add(node, where, fmt::format("expected min < max{}, got {} .. {}", t.log ? " and min > 0 with log" : "", t.min, t.max));
    }
  }
  const YAML::Node grid = node["grid"];
  if (grid && grid.IsSequence() && grid.size() > 0) {
    for (const YAML::Node& v : grid) {
      if (!v.IsScalar()) p.add(v, where + ".grid", "expected a list of single values");
      else t.grid.push_back(v.Scalar());
    }
  } else if (t.continuous && (!grid || grid.IsScalar())) {
    int n = 5;
    try {
      if (grid) n = grid.as<int>();
    } catch (const YAML::Exception&) {
      n = 0;
    }
    if (n < 1 || n > 100) p.add(grid, where + ".grid", "expected a list of values or a number of grid points (1 to 100)");
    else t.grid = spacedValues(t.min, t.max, n, t.log);
  } else {
    p.add(grid ? grid : node, where + ".grid", "expected a non-empty list of values (or min and max)");
  }
  return t;
}

/// `flights:`, a list of {log, truth | distance_m, labels}; paths relative to the tune file.
void parseFlights(const YAML::Node& list, const std::string& path, TuneSpec& spec, IssueList& p) {
  if (!list.IsSequence() || list.size() == 0) {
    p.add(list, "flights", "expected a list of {log: FILE, truth: truth.csv or distance_m: METRES, labels: {...}}");
    return;
  }
  const fs::path base = fs::path(path).parent_path();
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node f = list[i];
    const std::string where = fmt::format("flights[{}]", i);
    if (!f.IsMap() || !f["log"] || !f["log"].IsScalar()) {
      p.add(f, where, "expected a map with log: FILE");
      continue;
    }
    p.unknownKeys(f, {"log", "truth", "distance_m", "labels"}, where);
    TuneFlight flight;
    flight.where = fmt::format("{}: {}", path, where);
    flight.log = (base / f["log"].as<std::string>()).lexically_normal().string();
    if (f["truth"]) flight.truth = (base / f["truth"].as<std::string>()).lexically_normal().string();
    if (f["distance_m"]) flight.distance_m = f["distance_m"].as<double>();
    if (f["truth"] && f["distance_m"]) p.add(f["distance_m"], where + ".distance_m", "expected truth: or distance_m:, not both");
    if (f["distance_m"] && !(flight.distance_m > 0)) p.add(f["distance_m"], where + ".distance_m", "expected a distance > 0 (m)");
    if (const YAML::Node labels = f["labels"]) {
      if (!labels.IsMap()) p.add(labels, where + ".labels", "expected a map of condition: value");
      else for (const auto& kv : labels) flight.labels[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
    spec.flights.push_back(flight);
  }
}

TuneSpec loadTuneUnchecked(const std::string& path) {
  IssueList p{path, {}};
  const YAML::Node root = loadYamlFile(path, "tune file");
  if (!root.IsMap()) throw ConfigError({{path, 1, "", "expected a map of tune keys"}});
  p.unknownKeys(root, {"runs", "flights", "estimator", "estimators", "parameters", "objective", "folds", "search"}, "");
  TuneSpec spec;
  spec.file = path;
  if (root["runs"] && root["flights"]) {
    p.add(root["flights"], "flights", "expected runs: or flights:, not both");
  } else if (root["flights"]) {
    parseFlights(root["flights"], path, spec, p);
  } else if (!root["runs"] || !root["runs"].IsScalar()) {
    p.add(root, "runs", "missing: name a batch's output folder (runs.jsonl and runs/), or list flights:");
  } else {
    spec.runs_dir = (fs::path(path).parent_path() / root["runs"].as<std::string>()).lexically_normal().string();
  }
  estimator::EstimatorsOptions base;
  if (root["estimators"]) {
    spec.base = root["estimators"];
    try {
      readEstimators(spec.base, path, base);
    } catch (const ConfigError& e) {
      p.issues.insert(p.issues.end(), e.issues().begin(), e.issues().end());
    }
  }
  std::vector<std::string> names = estimator::estimatorNames();
  for (const auto& [name, external] : base.external) names.push_back(name);
  if (!root["estimator"] || !root["estimator"].IsScalar() ||
      std::find(names.begin(), names.end(), root["estimator"].as<std::string>()) == names.end()) {
    p.add(root["estimator"] ? root["estimator"] : root, "estimator",
          fmt::format("expected one of {} (an external one named under estimators.external)", fmt::join(names, ", ")));
    throw ConfigError(p.issues);
  }
  spec.estimator = root["estimator"].as<std::string>();
  const bool external = isExternal(base, spec.estimator);
  const YAML::Node known = estimatorSection(estimatorsYaml(base), spec.estimator, external);
  const YAML::Node params = root["parameters"];
  if (!params || !params.IsSequence() || params.size() == 0) {
    p.add(params ? params : root, "parameters", "expected a non-empty list of parameters");
  } else {
    size_t grid = 1;
    for (size_t i = 0; i < params.size(); ++i) {
      spec.parameters.push_back(parseParameter(params[i], i, known, external, p));
      grid *= std::max<size_t>(1, spec.parameters.back().grid.size());
    }
    if (grid > kMaxGrid) p.add(params, "parameters", fmt::format("the grid has {} settings, more than {}: fewer grid values", grid, kMaxGrid));
  }
  if (const YAML::Node o = root["objective"]) {
    p.unknownKeys(o, {"value", "statistic"}, "objective");
    if (o["value"]) spec.value = o["value"].as<std::string>();
    if (spec.value != "error_pct" && spec.value != "error_m" && spec.value != "rmse_m") {
      p.add(o["value"], "objective.value", fmt::format("expected error_pct, error_m or rmse_m, got '{}'", spec.value));
    }
    const std::string s = o["statistic"] ? o["statistic"].as<std::string>() : "mean_abs";
    if (s == "mean_abs") spec.statistic = TuneStatistic::MeanAbs;
    else if (s == "max_abs") spec.statistic = TuneStatistic::MaxAbs;
    else if (s == "p90_abs") spec.statistic = TuneStatistic::P90Abs;
    else p.add(o["statistic"], "objective.statistic", fmt::format("expected mean_abs, max_abs or p90_abs, got '{}'", s));
  }
  if (const YAML::Node f = root["folds"]) {
    p.unknownKeys(f, {"by"}, "folds");
    if (f["by"]) spec.fold_by = f["by"].as<std::string>();
  }
  if (const YAML::Node s = root["search"]) {
    p.unknownKeys(s, {"evaluations"}, "search");
    if (s["evaluations"]) spec.evaluations = s["evaluations"].as<int>();
    if (spec.evaluations < 0 || spec.evaluations > 100000) p.add(s["evaluations"], "search.evaluations", "expected 0 to 100000");
  }
  const bool by_hand = std::any_of(spec.flights.begin(), spec.flights.end(), [](const TuneFlight& f) { return f.distance_m > 0; });
  if (by_hand && spec.value == "rmse_m") {
    p.add(root["objective"], "objective.value", "expected error_pct or error_m: a distance measured by hand has no track to take an RMSE along");
  }
  if (!p.issues.empty()) throw ConfigError(p.issues);
  return spec;
}

/// A recorded flight as the tuner needs it.
StoredRun loadFlight(const TuneFlight& f, size_t index) {
  StoredRun run;
  run.id = fmt::format("flight{}", index + 1);
  run.labels = f.labels;
  estimator::FlightLog flight = estimator::readFlightLogFile(f.log);
  run.log = std::move(flight.log);
  if (run.log.size() < 2) throw estimator::LogError(fmt::format("{}: {} has {} readout(s), too few to tune on", f.where, f.log, run.log.size()));
  if (!f.truth.empty()) {
    run.truth = estimator::readReferenceFile(f.truth);
  } else if (f.distance_m > 0) {
    run.truth.t_us = {run.log.front().t_us, run.log.back().t_us};
    run.truth.distance_m = {0, f.distance_m};
  } else if (flight.truth) {
    run.truth = std::move(*flight.truth);
  } else {
    throw estimator::LogError(fmt::format("{}: {} carries no ground truth: give truth: or distance_m:", f.where, f.log));
  }
  return run;
}

}  // namespace

TuneSpec loadTune(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadTuneUnchecked(path); });
}

std::vector<StoredRun> loadStoredRuns(const std::string& dir) {
  if (!fs::is_regular_file(fs::path(dir) / "runs.jsonl")) {
    throw ConfigError({{dir, 0, "runs", fmt::format("'{}' holds no runs.jsonl: name a batch's output folder", dir)}});
  }
  std::vector<StoredRun> runs;
  for (const auto& [id, record] : readRuns(dir)) {
    if (record.value("status", std::string()) != "ok") continue;
    StoredRun run;
    run.id = id;
    for (const auto& [axis, label] : record.at("labels").items()) run.labels[axis] = label.get<std::string>();
    const fs::path folder = fs::path(dir) / "runs" / id;
    run.log = estimator::readLogFile((folder / "log.csv").string());
    for (const std::string& path : extraSensorLogs(folder.string())) run.extra_logs.push_back(estimator::readLogFile(path));
    run.truth = estimator::readReferenceFile((folder / "truth.csv").string());
    runs.push_back(std::move(run));
  }
  if (runs.empty()) throw ConfigError({{dir, 0, "runs", fmt::format("'{}' has no finished runs", dir)}});
  return runs;
}

std::vector<StoredRun> loadTuneRuns(const TuneSpec& spec) {
  if (!spec.runs_dir.empty()) return loadStoredRuns(spec.runs_dir);
  std::vector<StoredRun> runs;
  for (size_t i = 0; i < spec.flights.size(); ++i) runs.push_back(loadFlight(spec.flights[i], i));
  return runs;
}

}  // namespace tunnelsim::sim
