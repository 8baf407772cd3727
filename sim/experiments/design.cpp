#include "sim/experiments/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlopt.hpp>
#include <numeric>
#include <random>

#include "sim/config/binder.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/module/module_options.hpp"
#include "sim/random.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

using Overrides = std::vector<std::pair<std::string, YAML::Node>>;

std::string valueText(double v) { return fmt::format("{:.6g}", v); }

Overrides overridesOf(const YAML::Node& n, const std::string& where, IssueList& p) {
  Overrides out;
  if (n.IsNull()) return out;
  if (!n.IsMap()) {
    p.add(n, where, "expected a map of scenario key paths to values");
    return out;
  }
  for (const auto& kv : n) out.emplace_back(kv.first.as<std::string>(), kv.second);
  return out;
}

double number(const YAML::Node& n, const std::string& where, IssueList& p, double fallback) {
  if (!n) return fallback;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    p.add(n, where, "expected a number");
    return fallback;
  }
}

void parseChoices(const YAML::Node& n, DesignSpec& spec, IssueList& p) {
  if (!n) return;
  if (!n.IsMap()) return p.add(n, "choices", "expected {choice: {option: {key path: value}}}");
  for (const auto& c : n) {
    DesignChoice choice{c.first.as<std::string>(), {}, {}};
    const std::string where = "choices." + choice.name;
    if (!c.second.IsMap() || c.second.size() == 0) {
      p.add(c.second, where, "expected a map of named options, each a map of overrides");
      continue;
    }
    for (const auto& o : c.second) {
      choice.options.push_back(o.first.as<std::string>());
      choice.overrides.push_back(overridesOf(o.second, where + "." + choice.options.back(), p));
    }
    spec.choices.push_back(choice);
  }
}

bool isBounds(const YAML::Node& n) { return n.IsMap() && n["min"] && n["max"]; }

/// {min, max} as two numbers, an unknown key or a non-number reported.
void readBounds(const YAML::Node& n, const std::string& where, IssueList& p, double& min, double& max) {
  p.unknownKeys(n, {"min", "max"}, where);
  min = number(n["min"], where + ".min", p, 0);
  max = number(n["max"], where + ".max", p, 0);
}

void parseRanges(const YAML::Node& n, DesignSpec& spec, IssueList& p) {
  if (!n) return;
  if (!n.IsMap()) return p.add(n, "ranges", "expected {key path: {min, max}}");
  for (const auto& r : n) {
    DesignRange range{r.first.as<std::string>(), 0, 0};
    const std::string where = "ranges." + range.key;
    if (!isBounds(r.second)) {
      p.add(r.second, where, "expected {min, max}");
      continue;
    }
    readBounds(r.second, where, p, range.min, range.max);
    if (!(range.min < range.max)) p.add(r.second, where, "expected min < max");
    spec.ranges.push_back(range);
  }
}

void parseUnknowns(const YAML::Node& n, DesignSpec& spec, IssueList& p) {
  if (!n) return;
  if (!n.IsMap()) return p.add(n, "unknowns", "expected {key path: {min, max} or [values]}");
  for (const auto& u : n) {
    DesignUnknown unknown{u.first.as<std::string>(), 0, 0, {}};
    const std::string where = "unknowns." + unknown.key;
    if (u.second.IsSequence() && u.second.size() > 0) {
      for (size_t i = 0; i < u.second.size(); ++i)
        unknown.values.push_back(number(u.second[i], fmt::format("{}[{}]", where, i), p, 0));
    } else if (isBounds(u.second)) {
      readBounds(u.second, where, p, unknown.min, unknown.max);
      if (!(unknown.min <= unknown.max)) p.add(u.second, where, "expected min <= max");
    } else {
      p.add(u.second, where, "expected {min, max} or a non-empty list of values");
      continue;
    }
    spec.unknowns.push_back(unknown);
  }
}

DesignSpec loadDesignUnchecked(const std::string& path) {
  IssueList p{path, {}};
  const YAML::Node root = loadYamlFile(path, "design file");
  if (!root.IsMap()) throw ConfigError({{path, 1, "", "expected a map of design keys"}});
  p.unknownKeys(root, {"batch", "choices", "ranges", "unknowns", "unknown_samples", "unknown_seed", "constraints",
                       "objective", "fidelity", "max_evaluations", "calibration_error_pct", "sensitivity", "band_check"}, "");
  DesignSpec spec;
  spec.file = path;
  if (!root["batch"] || !root["batch"].IsScalar()) {
    p.add(root, "batch", "missing: name the batch whose matrix gives the conditions and seeds");
    throw ConfigError(p.issues);
  }
  spec.conditions = loadBatch((fs::path(path).parent_path() / root["batch"].as<std::string>()).lexically_normal().string());
  parseChoices(root["choices"], spec, p);
  parseRanges(root["ranges"], spec, p);
  parseUnknowns(root["unknowns"], spec, p);
  spec.unknown_samples = static_cast<int>(number(root["unknown_samples"], "unknown_samples", p, 1));
  spec.unknown_seed = static_cast<uint64_t>(number(root["unknown_seed"], "unknown_seed", p, 1));
  if (spec.unknown_samples < 1) p.add(root["unknown_samples"], "unknown_samples", "expected at least 1");
  if (const YAML::Node c = root["constraints"]) {
    p.unknownKeys(c, {"max_power_w", "max_mass_g"}, "constraints");
    spec.constraints_line = c.Mark().line + 1;
    spec.max_power_w = number(c["max_power_w"], "constraints.max_power_w", p, 0);
    spec.max_mass_g = number(c["max_mass_g"], "constraints.max_mass_g", p, 0);
  }
  if (const YAML::Node o = root["objective"]) {
    p.unknownKeys(o, {"percentile", "estimators"}, "objective");
    spec.percentile = number(o["percentile"], "objective.percentile", p, 90);
    if (!(spec.percentile >= 0 && spec.percentile <= 100)) p.add(o["percentile"], "objective.percentile", "expected 0..100");
    if (const YAML::Node e = o["estimators"]) {
      if (!e.IsSequence()) p.add(e, "objective.estimators", "expected a list of estimator names");
      else
        for (const YAML::Node& name : e) spec.estimators.push_back(name.as<std::string>());
    }
  }
  if (const YAML::Node f = root["fidelity"]) {
    p.unknownKeys(f, {"screen_distance_m", "confirm_distance_m", "confirm_best"}, "fidelity");
    spec.screen_distance_m = number(f["screen_distance_m"], "fidelity.screen_distance_m", p, 4);
    spec.confirm_distance_m = number(f["confirm_distance_m"], "fidelity.confirm_distance_m", p, 12);
    spec.confirm_best = static_cast<int>(number(f["confirm_best"], "fidelity.confirm_best", p, 3));
    if (!(spec.screen_distance_m > 0 && spec.confirm_distance_m > 0))
      p.add(f, "fidelity", "expected positive distances");
  }
  spec.max_evaluations = static_cast<int>(number(root["max_evaluations"], "max_evaluations", p, 8));
  spec.calibration_error_pct = number(root["calibration_error_pct"], "calibration_error_pct", p, 0);
  for (auto [key, flag] : {std::pair{"sensitivity", &spec.sensitivity}, std::pair{"band_check", &spec.band_check}}) {
    if (const YAML::Node n = root[key]) {
      try {
        *flag = n.as<bool>();
      } catch (const YAML::Exception&) {
        p.add(n, key, "expected true or false");
      }
    }
  }
  if (!p.issues.empty()) throw ConfigError(p.issues);
  return spec;
}

/// Linear interpolation between closest ranks (numpy's default).
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q / 100 * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

/// The overrides one design at one length puts on every run.
Overrides designOverrides(const DesignSpec& spec, const Design& d, double distance_m) {
  Overrides o;
  for (size_t c = 0; c < spec.choices.size(); ++c) {
    for (const auto& kv : spec.choices[c].overrides[d.option[c]]) o.push_back(kv);
  }
  for (size_t r = 0; r < spec.ranges.size(); ++r) o.emplace_back(spec.ranges[r].key, YAML::Node(valueText(d.values[r])));
  o.emplace_back("trajectory.distance_m", YAML::Node(valueText(distance_m)));
  return o;
}

/// An unknown's value at x in [0, 1]: a range's point, or a list's entry (x = 1 its last).
double unknownValue(const DesignUnknown& u, double x) {
  if (u.values.empty()) return u.min + x * (u.max - u.min);
  return u.values[std::min(u.values.size() - 1, static_cast<size_t>(x * u.values.size()))];
}

/// Where in the unknowns' space a design is flown: a point of [0, 1]^d per sample.
using UnknownPoints = std::vector<std::vector<double>>;

UnknownPoints searchPoints(const DesignSpec& spec) {
  return haltonPoints(static_cast<size_t>(spec.unknown_samples), spec.unknowns.size(), spec.unknown_seed);
}

/// The sequence's next unknown_samples points, which the search did not fly.
UnknownPoints heldOutPoints(const DesignSpec& spec) {
  const size_t n = static_cast<size_t>(spec.unknown_samples);
  UnknownPoints points = haltonPoints(2 * n, spec.unknowns.size(), spec.unknown_seed);
  points.erase(points.begin(), points.begin() + n);
  return points;
}

/// One point: every unknown at the middle of its range or list.
UnknownPoints centrePoint(const DesignSpec& spec) { return {std::vector<double>(spec.unknowns.size(), 0.5)}; }

/// Each unknown at its two ends, the others at the middle of theirs: 2 points per unknown.
UnknownPoints endPoints(const DesignSpec& spec) {
  UnknownPoints points;
  for (size_t k = 0; k < spec.unknowns.size(); ++k) {
    for (double end : {0.0, 1.0}) {
      points.emplace_back(spec.unknowns.size(), 0.5);
      points.back()[k] = end;
    }
  }
  return points;
}

/// The conditions batch with the unknowns' samples as its variants and the design's overrides on all.
BatchSpec designBatch(const DesignSpec& spec, const Design& d, double distance_m, const UnknownPoints& points,
                      uint64_t seed_shift = 0) {
  BatchSpec b = spec.conditions;
  b.report_algorithm_axes.reset();
  b.variants.clear();
  for (BatchAxis& a : b.axes) {
    if (seed_shift == 0 || a.keys != std::vector<std::string>{"seed"}) continue;
    // New nodes, not assigned into these: a YAML::Node copy shares its node with the spec's.
    std::vector<YAML::Node> shifted;
    for (size_t i = 0; i < a.values.size(); ++i) {
      const uint64_t seed = a.values[i].as<uint64_t>() + seed_shift;
      shifted.emplace_back(seed);
      a.labels[i] = std::to_string(seed);
    }
    a.values = std::move(shifted);
  }
  const Overrides common = designOverrides(spec, d, distance_m);
  for (size_t s = 0; s < points.size(); ++s) {
    BatchVariant v{spec.unknowns.empty() ? "" : fmt::format("u{}", s + 1), common};
    for (size_t k = 0; k < spec.unknowns.size(); ++k) {
      v.overrides.emplace_back(spec.unknowns[k].key, YAML::Node(valueText(unknownValue(spec.unknowns[k], points[s][k]))));
    }
    b.variants.push_back(v);
  }
  return b;
}

/// The batch's condition of a run: its labels on every axis but the seed.
std::string conditionOf(const BatchSpec& b, const nlohmann::json& record) {
  std::vector<std::string> labels;
  for (const BatchAxis& a : b.axes) {
    if (a.name != "seed" && record["labels"].contains(a.name)) labels.push_back(record["labels"][a.name].get<std::string>());
  }
  return fmt::format("{}", fmt::join(labels, ", "));
}

/// The scenario of a design batch's first run.
ScenarioConfig firstRunConfig(const BatchSpec& b) { return loadRunConfig(b, expandBatch(b).front()); }

/// What a design's module costs, from the parts table: nothing is flown.
ModuleCost designCost(const BatchSpec& b) { return moduleCost(firstRunConfig(b).module); }

bool withinBudget(const DesignSpec& spec, const ModuleCost& cost) {
  return (spec.max_power_w <= 0 || cost.power_w <= spec.max_power_w) &&
         (spec.max_mass_g <= 0 || cost.mass_g <= spec.max_mass_g);
}

/// The next combination of the choices' options (the first choice counting fastest); false
/// after the last.
bool nextCombination(const DesignSpec& spec, std::vector<int>& option) {
  size_t c = 0;
  while (c < option.size() && ++option[c] == int(spec.choices[c].options.size())) option[c++] = 0;
  return c < option.size();
}

/// Throws ConfigError, naming the constraints' line, when no combination keeps to the budget
/// at the centre or any corner of the ranges (where a module's cost is least or most).
void requireADesignWithinBudget(const DesignSpec& spec) {
  if (spec.max_power_w <= 0 && spec.max_mass_g <= 0) return;
  double least_power = INFINITY, least_mass = INFINITY;
  std::vector<int> option(spec.choices.size(), 0);
  const size_t corners = size_t(1) << std::min<size_t>(spec.ranges.size(), 10);
  const UnknownPoints centre = centrePoint(spec);
  do {
    for (size_t corner = 0; corner <= corners; ++corner) {  // the last one is the centre
      Design d{option, {}};
      for (size_t r = 0; r < spec.ranges.size(); ++r) {
        const DesignRange& range = spec.ranges[r];
        d.values.push_back(corner == corners ? 0.5 * (range.min + range.max) : (corner >> r & 1) ? range.max : range.min);
      }
      const ModuleCost cost = designCost(designBatch(spec, d, spec.screen_distance_m, centre));
      if (withinBudget(spec, cost)) return;
      least_power = std::min(least_power, cost.power_w), least_mass = std::min(least_mass, cost.mass_g);
    }
  } while (nextCombination(spec, option));
  throw ConfigError({{spec.file, spec.constraints_line, "constraints",
                      fmt::format("no design keeps to the budget: the least power any needs is {:.1f} W, the least "
                                  "mass {:.0f} g",
                                  least_power, least_mass)}});
}

class Evaluator {
 public:
  Evaluator(const DesignSpec& spec, const DesignOptions& o) : spec_(spec), o_(o) {}

  /// The design flown at `points` of the unknowns; scored on `estimator` alone when one is named,
  /// else on the best of those the spec allows.
  DesignScore at(const Design& d, double distance_m, const UnknownPoints& points, const std::string& estimator = "",
                 uint64_t seed_shift = 0) {
    const BatchSpec b = designBatch(spec_, d, distance_m, points, seed_shift);
    DesignScore s;
    const ModuleCost cost = designCost(b);
    s.power_w = cost.power_w;
    s.mass_g = cost.mass_g;
    s.feasible = withinBudget(spec_, cost);
    if (!s.feasible) return s;
    std::string text = seed_shift ? fmt::format("seeds+{};", seed_shift) : "";  // the evaluation's folder: its overrides and every sample's
    for (const BatchVariant& v : b.variants) {
      text += v.name + ":";
      for (const auto& [key, value] : v.overrides) text += key + "=" + yamlText(value) + ";";
    }
    const std::string dir =
        (fs::path(o_.out_dir) / "evaluations" / fmt::format("{:016x}", streamSeed(spec_.unknown_seed, text))).string();
    const std::map<std::string, nlohmann::json> records = runSearchPoint(b, dir, o_.jobs, o_.cancel, runs_);
    std::map<std::string, std::vector<double>> errors;
    // estimator -> the unknowns' sample (or the seed) -> its errors
    std::map<std::string, std::map<std::string, std::vector<double>>> by_sample, by_seed, by_condition;
    std::map<std::string, std::vector<RunDiagnostics>> diagnostics;  // per condition
    std::vector<std::string> condition_order;
    for (const auto& [id, record] : records) {  // this evaluation's runs only (readBatchRuns)
      ++s.runs;
      if (!record.contains("result")) {
        ++s.failed;
        continue;
      }
      const std::string condition = conditionOf(b, record);
      if (!diagnostics.count(condition)) condition_order.push_back(condition);
      diagnostics[condition].push_back(diagnosticsOf(record["result"]));
      for (const auto& [name, e] : record["result"]["estimators"].items()) {
        const bool allowed = estimator.empty() ? spec_.estimators.empty() ||
                                                     std::count(spec_.estimators.begin(), spec_.estimators.end(), name)
                                               : name == estimator;
        if (allowed) {
          const double error = std::abs(e["error_pct"].get<double>());
          errors[name].push_back(error);
          by_sample[name][record["labels"].value("variant", "")].push_back(error);
          by_seed[name][record["labels"].value("seed", "")].push_back(error);
          by_condition[name][condition].push_back(error);
        }
      }
    }
    s.objective_pct = INFINITY;
    for (const auto& [name, v] : errors) {
      const double objective = percentile(v, spec_.percentile);
      if (objective < s.objective_pct) {
        s.objective_pct = objective;
        s.estimator = name;
        s.worst_pct = *std::max_element(v.begin(), v.end());
      }
    }
    if (!s.estimator.empty()) {
      const auto band = [&](const std::map<std::string, std::vector<double>>& groups, double& low, double& high) {
        low = INFINITY, high = -INFINITY;
        for (const auto& [label, v] : groups) {
          const double p = percentile(v, spec_.percentile);
          low = std::min(low, p), high = std::max(high, p);
        }
      };
      band(by_sample[s.estimator], s.unknowns_low_pct, s.unknowns_high_pct);
      band(by_seed[s.estimator], s.seeds_low_pct, s.seeds_high_pct);
      for (const BatchVariant& v : b.variants) {
        const auto found = by_sample[s.estimator].find(v.name);
        s.sample_pct.push_back(found == by_sample[s.estimator].end() ? NAN : percentile(found->second, spec_.percentile));
      }
      for (const std::string& name : condition_order) {
        const std::vector<double>& v = by_condition[s.estimator][name];
        if (v.empty()) continue;
        s.conditions.push_back({name, percentile(v, spec_.percentile), *std::max_element(v.begin(), v.end()),
                                meanDiagnostics(diagnostics[name]), v.size()});
      }
    }
    flights_ += s.runs;
    return s;
  }
  size_t runs() const { return runs_; }
  size_t flights() const { return flights_; }

 private:
  const DesignSpec& spec_;
  const DesignOptions& o_;
  size_t runs_ = 0, flights_ = 0;
};

/// The recommendation flown at full length at each unknown's two ends (the others at the middle),
/// scored on its own algorithm; largest swing first.
std::vector<UnknownSwing> sensitivityOf(const DesignSpec& spec, const DesignReport& report, Evaluator& eval,
                                        const std::function<void(const std::string&)>& say) {
  const DesignResult& best = report.results[report.best];
  const DesignScore ends = eval.at(best.design, spec.confirm_distance_m, endPoints(spec), best.confirm.estimator);
  std::vector<UnknownSwing> swings;
  for (size_t k = 0; k < spec.unknowns.size() && 2 * k + 1 < ends.sample_pct.size(); ++k) {
    const DesignUnknown& u = spec.unknowns[k];
    swings.push_back({u.key, unknownValue(u, 0), unknownValue(u, 1), ends.sample_pct[2 * k], ends.sample_pct[2 * k + 1]});
    say(fmt::format("sensitivity {}: p{:g} {:.1f} % at {}, {:.1f} % at {}", u.key, spec.percentile, swings.back().low_pct,
                    valueText(swings.back().low), swings.back().high_pct, valueText(swings.back().high)));
  }
  std::stable_sort(swings.begin(), swings.end(), [](const UnknownSwing& a, const UnknownSwing& b) { return a.swing() > b.swing(); });
  return swings;
}

std::string labelOf(const DesignSpec& spec, const Design& d) {
  std::vector<std::string> parts;
  for (size_t c = 0; c < spec.choices.size(); ++c) parts.push_back(spec.choices[c].options[d.option[c]]);
  for (size_t r = 0; r < spec.ranges.size(); ++r) parts.push_back(spec.ranges[r].key + "=" + valueText(d.values[r]));
  return fmt::format("{}", fmt::join(parts, ", "));
}

/// Spearman's ρ: the Pearson correlation of the ranks (ties share their mean rank).
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<size_t> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (size_t i = 0; i < order.size();) {
      size_t j = i;
      while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
      for (size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * (i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = double(a.size());
  if (n < 2) return 0;
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n, mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb), saa += (ra[i] - ma) * (ra[i] - ma), sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
}

/// Confirms the best screened designs at full length, picks the recommendation, and flies its
/// sensitivity and its band's check as the spec asks.
void confirmBest(const DesignSpec& spec, DesignReport& report, Evaluator& eval,
                 const std::function<void(const std::string&)>& say) {
  std::vector<int> order;
  for (size_t i = 0; i < report.results.size(); ++i)
    if (report.results[i].screen.feasible && report.results[i].screen.runs > report.results[i].screen.failed)
      order.push_back(int(i));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return report.results[a].screen.objective_pct < report.results[b].screen.objective_pct;
  });
  std::vector<double> screened, confirmed;
  for (size_t k = 0; k < order.size() && int(k) < spec.confirm_best; ++k) {
    DesignResult& r = report.results[order[k]];
    r.confirm = eval.at(r.design, spec.confirm_distance_m, searchPoints(spec));
    r.confirmed = true;
    say(fmt::format("confirm {}: {} p{:g} {:.1f} %, worst {:.1f} %", r.label, r.confirm.estimator, spec.percentile,
                    r.confirm.objective_pct, r.confirm.worst_pct));
    screened.push_back(r.screen.objective_pct);
    confirmed.push_back(r.confirm.objective_pct);
    if (report.best < 0 || r.confirm.objective_pct < report.results[report.best].confirm.objective_pct)
      report.best = order[k];
  }
  report.rank_correlation = spearman(screened, confirmed);
  if (spec.sensitivity && report.best >= 0 && !spec.unknowns.empty()) report.sensitivity = sensitivityOf(spec, report, eval, say);
  if (spec.band_check && report.best >= 0) {
    const DesignResult& best = report.results[report.best];
    report.held_out = eval.at(best.design, spec.confirm_distance_m, heldOutPoints(spec), best.confirm.estimator,
                              kHeldOutSeedShift);
    report.band_checked = true;
    say(fmt::format("band check {}: p{:g} {:.1f} % on samples and seeds the search did not use", best.label,
                    spec.percentile, report.held_out.objective_pct));
  }
}

}  // namespace

DesignSpec loadDesign(const std::string& path) {
  const DesignSpec spec = reportingYamlShape(path, [&] { return loadDesignUnchecked(path); });
  requireADesignWithinBudget(spec);
  return spec;
}

std::vector<std::vector<double>> haltonPoints(size_t n, size_t d, uint64_t seed) {
  static const int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  std::mt19937_64 rng(streamSeed(seed, "design/unknowns"));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> shift(d);
  for (double& s : shift) s = uniform(rng);
  std::vector<std::vector<double>> points(n, std::vector<double>(d));
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 0; k < d; ++k) {
      const int base = kPrimes[k % 16];
      double f = 1, r = 0;
      for (size_t j = i; j > 0; j /= base) f /= base, r += f * double(j % base);  // radical inverse of i
      points[i][k] = std::fmod(r + shift[k], 1.0);
    }
  }
  return points;
}

DesignReport searchDesigns(const DesignSpec& spec, const DesignOptions& o) {
  auto say = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  Evaluator eval(spec, o);
  DesignReport report;
  std::vector<int> option(spec.choices.size(), 0);
  report.sharded = o.shards > 1;
  int combination = 0;
  auto screen = [&](const Design& d) {
    DesignResult r{d, labelOf(spec, d), eval.at(d, spec.screen_distance_m, searchPoints(spec)), false, {}};
    say(fmt::format("screen {}: {}", r.label,
                    r.screen.feasible ? fmt::format("{} p{:g} {:.1f} %, worst {:.1f} %, {:.1f} W, {:.0f} g", r.screen.estimator,
                                                    spec.percentile, r.screen.objective_pct, r.screen.worst_pct,
                                                    r.screen.power_w, r.screen.mass_g)
                                      : fmt::format("over the budget ({:.1f} W, {:.0f} g)", r.screen.power_w, r.screen.mass_g)));
    report.results.push_back(r);
    return r.screen.feasible ? r.screen.objective_pct : 1e9;
  };
  try {
    for (;; ++combination) {
      Design d{option, {}};
      for (const DesignRange& r : spec.ranges) d.values.push_back(0.5 * (r.min + r.max));
      if (combination % o.shards != o.shard) {
        // another shard's combination
      } else if (spec.ranges.empty()) {
        screen(d);
      } else {
        // Derivative-free and bounded: each evaluation is a batch of short runs.
        nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(spec.ranges.size()));
        std::vector<double> lo, hi;
        for (const DesignRange& r : spec.ranges) lo.push_back(r.min), hi.push_back(r.max);
        opt.set_lower_bounds(lo);
        opt.set_upper_bounds(hi);
        opt.set_maxeval(spec.max_evaluations);
        std::vector<double> step;
        for (const DesignRange& r : spec.ranges) step.push_back(0.25 * (r.max - r.min));
        opt.set_initial_step(step);
        std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& x) {
          Design at = d;
          for (size_t k = 0; k < x.size(); ++k) at.values[k] = std::stod(valueText(x[k]));  // as the runs see it
          return screen(at);
        };
        opt.set_min_objective(
            [](const std::vector<double>& x, std::vector<double>&, void* f) {
              return (*static_cast<std::function<double(const std::vector<double>&)>*>(f))(x);
            },
            &objective);
        std::vector<double> x = d.values;
        double best = 0;
        try {
          opt.optimize(x, best);
        } catch (const nlopt::roundoff_limited&) {
        }
      }
      if (!nextCombination(spec, option)) break;
    }
    if (!report.sharded) confirmBest(spec, report, eval, say);  // a shard only screens
  } catch (const ScenarioCancelled&) {
    report.cancelled = true;
  }
  report.runs = eval.runs(), report.flights = eval.flights();
  return report;
}

size_t importEvaluations(const std::vector<std::string>& from, const std::string& out_dir) {
  const fs::path into = fs::path(out_dir) / "evaluations";
  fs::create_directories(into);
  size_t copied = 0;
  for (const std::string& dir : from) {
    const fs::path evaluations = fs::path(dir) / "evaluations";
    if (!fs::is_directory(evaluations)) throw std::runtime_error(dir + ": no evaluations/ folder (is it a design's --out?)");
    for (const fs::directory_entry& e : fs::directory_iterator(evaluations)) {
      const fs::path target = into / e.path().filename();
      if (!e.is_directory() || fs::exists(target)) continue;
      const fs::path aside = into / (e.path().filename().string() + ".importing");
      fs::remove_all(aside);
      fs::copy(e.path(), aside, fs::copy_options::recursive);
      fs::rename(aside, target);
      ++copied;
    }
  }
  return copied;
}

ScenarioConfig recommendedConfig(const DesignSpec& spec, const DesignReport& report) {
  return firstRunConfig(designBatch(spec, report.results.at(report.best).design, spec.confirm_distance_m, centrePoint(spec)));
}

namespace {

/// The recommendation's conditions, worst first, each with the mechanism its runs' diagnostics name.
std::string boundsMarkdown(const DesignSpec& spec, const DesignScore& c) {
  std::vector<DesignCondition> conditions = c.conditions;
  std::stable_sort(conditions.begin(), conditions.end(),
                   [](const DesignCondition& a, const DesignCondition& b) { return a.objective_pct > b.objective_pct; });
  std::string md = fmt::format("Where it is bounded: each condition's p{:g} and worst over the unknowns and seeds, with "
                               "{}, worst first, and the mechanism that dominates it:\n\n",
                               spec.percentile, c.estimator);
  md += "| condition | p | worst | runs | frames passed | mechanism |\n|---|---|---|---|---|---|\n";
  for (const DesignCondition& x : conditions) {
    md += fmt::format("| {} | {:.1f} % | {:.1f} % | {} | {:.0f} % | {} |\n", x.name, x.objective_pct, x.worst_pct, x.runs,
                      100 * x.mean.valid_frame_fraction, dominantReason(x.mean));
  }
  return md + "\n";
}

/// The band held against samples of the unknowns and seeds the search did not fly.
std::string bandCheckMarkdown(const DesignSpec& spec, const DesignReport& report) {
  if (!report.band_checked) return "";
  const DesignScore& c = report.results[report.best].confirm;
  const DesignScore& h = report.held_out;
  const double low = std::max(0.0, std::min(c.unknowns_low_pct, c.seeds_low_pct) - spec.calibration_error_pct);
  const double high = std::max(c.unknowns_high_pct, c.seeds_high_pct) + spec.calibration_error_pct;
  const bool inside = h.objective_pct >= low && h.objective_pct <= high;
  return fmt::format(
      "The band checked: on the next {} sample(s) of the unknowns' sequence and the seeds shifted by {}, none of "
      "them flown by the search, it is p{:g} {:.1f} % (worst {:.1f} %, {} runs): **{}** the band's {:.1f}–{:.1f} %.\n\n",
      spec.unknown_samples, kHeldOutSeedShift, spec.percentile, h.objective_pct, h.worst_pct, h.runs - h.failed,
      inside ? "inside" : "outside", low, high);
}

/// Each unknown's swing of the recommendation, and the measurement worth taking first.
std::string sensitivityMarkdown(const DesignSpec& spec, const DesignReport& report) {
  if (report.sensitivity.empty()) return "";
  std::string md = fmt::format("Sensitivity to each unknown: the recommendation flown at {:g} m with each unknown at "
                               "its two ends, the others at the middle of theirs:\n\n",
                               spec.confirm_distance_m);
  md += fmt::format("| unknown | at its low end | p{0:g} | at its high end | p{0:g} | swing |\n|---|---|---|---|---|---|\n",
                    spec.percentile);
  for (const UnknownSwing& u : report.sensitivity) {
    md += fmt::format("| {} | {} | {:.1f} % | {} | {:.1f} % | {:.1f} points |\n", u.key, valueText(u.low), u.low_pct,
                      valueText(u.high), u.high_pct, u.swing());
  }
  const UnknownSwing& top = report.sensitivity.front();
  md += fmt::format("\nMeasuring `{}` before the trip would narrow the answer most: across its range it moves the "
                    "p{:g} by {:.1f} points.\n\n",
                    top.key, spec.percentile, top.swing());
  return md;
}

}  // namespace

std::vector<int> paretoFront(const DesignReport& report) {
  std::vector<int> front;
  const auto& r = report.results;
  auto usable = [&](const DesignResult& x) { return x.screen.feasible && !x.screen.estimator.empty(); };
  for (size_t i = 0; i < r.size(); ++i) {
    if (!usable(r[i])) continue;
    bool dominated = false;
    for (size_t j = 0; j < r.size() && !dominated; ++j) {
      if (j == i || !usable(r[j])) continue;
      const DesignScore &a = r[i].screen, &b = r[j].screen;
      const bool no_worse = b.objective_pct <= a.objective_pct && b.power_w <= a.power_w && b.mass_g <= a.mass_g;
      const bool better = b.objective_pct < a.objective_pct || b.power_w < a.power_w || b.mass_g < a.mass_g;
      dominated = no_worse && better;
    }
    if (!dominated) front.push_back(int(i));
  }
  return front;
}

std::string designMarkdown(const DesignSpec& spec, const DesignReport& report) {
  std::string md = fmt::format("# Design search: {}\n\n", spec.file);
  const size_t samples = static_cast<size_t>(spec.unknown_samples);
  md += fmt::format(
      "Each design flown over the conditions and seeds of {} × {} sample(s) of the unknowns; the objective is the "
      "{:g}th percentile of |error| in % of the distance flown, of the design's best algorithm{}. Screened at {:g} m a "
      "flight, the best {} confirmed at {:g} m. {} scenario runs.{}\n\n",
      spec.conditions.file, samples, spec.percentile,
      spec.estimators.empty() ? "" : fmt::format(" (of {})", fmt::join(spec.estimators, ", ")), spec.screen_distance_m,
      spec.confirm_best, spec.confirm_distance_m, report.flights, report.cancelled ? " **Stopped early.**" : "");
  if (spec.max_power_w > 0 || spec.max_mass_g > 0) {
    md += fmt::format("Budget: {} W, {} g.\n\n", spec.max_power_w > 0 ? valueText(spec.max_power_w) : "any",
                      spec.max_mass_g > 0 ? valueText(spec.max_mass_g) : "any");
  }
  if (report.best >= 0) {
    const DesignResult& b = report.results[report.best];
    const DesignScore& c = b.confirm;
    md += fmt::format("**Recommended:** {} with {}: p{:g} {:.1f} % (worst {:.1f} %) at {:g} m, {:.1f} W, {:.0f} g.\n\n",
                      b.label, c.estimator, spec.percentile, c.objective_pct, c.worst_pct, spec.confirm_distance_m,
                      c.power_w, c.mass_g);
    md += fmt::format(
        "Its band: within each sample of the unknowns p{0:g} {1:.1f}–{2:.1f} %, within each seed {3:.1f}–{4:.1f} %; "
        "the simulation's own error (the calibration's held-out RMS) {5}.\n\n",
        spec.percentile, c.unknowns_low_pct, c.unknowns_high_pct, c.seeds_low_pct, c.seeds_high_pct,
        spec.calibration_error_pct > 0 ? fmt::format("±{:.1f} % on top", spec.calibration_error_pct)
                                       : "not given (calibration_error_pct)");
    md += bandCheckMarkdown(spec, report) + boundsMarkdown(spec, c) + sensitivityMarkdown(spec, report);
    md += "What its sensor sees, each surface under each lighting preset (`contact_sheet.png`, in the batch's first "
          "condition, the unknowns at their middle):\n\n![the recommended design's contact sheet](contact_sheet.png)\n\n";
  }
  md += fmt::format("Rank correlation of the screen with the confirmation (Spearman, over the {} confirmed): {:.2f}\n\n",
                    std::count_if(report.results.begin(), report.results.end(), [](const DesignResult& r) { return r.confirmed; }),
                    report.rank_correlation);
  const std::vector<int> front = paretoFront(report);
  size_t failed = 0;
  for (const DesignResult& r : report.results) failed += r.screen.failed + r.confirm.failed;
  if (failed > 0) {
    md += fmt::format("**{} run(s) failed** (their records in evaluations/ say why); each design is scored on the runs "
                      "that finished, as its `failed` column counts.\n\n", failed);
  }
  md += "| design | power (W) | mass (g) | screen: algorithm | p | worst | confirm: algorithm | p | worst | failed | Pareto |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < report.results.size(); ++i) {
    const DesignResult& r = report.results[i];
    const bool on_front = std::count(front.begin(), front.end(), int(i)) > 0;
    if (!r.screen.feasible) {
      md += fmt::format("| {} | {:.1f} | {:.0f} | over the budget | | | | | | | |\n", r.label, r.screen.power_w, r.screen.mass_g);
      continue;
    }
    md += fmt::format("| {} | {:.1f} | {:.0f} | {} | {:.1f} % | {:.1f} % | {} | {} | {} | {} | {} |\n", r.label,
                      r.screen.power_w, r.screen.mass_g, r.screen.estimator, r.screen.objective_pct, r.screen.worst_pct,
                      r.confirmed ? r.confirm.estimator : "", r.confirmed ? fmt::format("{:.1f} %", r.confirm.objective_pct) : "",
                      r.confirmed ? fmt::format("{:.1f} %", r.confirm.worst_pct) : "", r.screen.failed + r.confirm.failed,
                      on_front ? "yes" : "");
  }
  return md;
}

std::string designBestYaml(const DesignSpec& spec, const DesignReport& report) {
  if (report.best < 0) return "# no design was confirmed\n";
  const DesignResult& b = report.results[report.best];
  std::string y = fmt::format("# The recommended design of {}: {} (p{:g} {:.1f} % with {})\n", spec.file, b.label,
                              spec.percentile, b.confirm.objective_pct, b.confirm.estimator);
  for (const auto& [key, value] : designOverrides(spec, b.design, spec.confirm_distance_m)) {
    if (key != "trajectory.distance_m") y += fmt::format("{}: {}\n", key, yamlText(value));
  }
  return y;
}

std::string designCsv(const DesignSpec&, const DesignReport& report) {
  std::string csv = "design,feasible,power_w,mass_g,screen_runs,screen_failed,screen_estimator,screen_objective_pct,"
                    "screen_worst_pct,confirmed,confirm_runs,confirm_failed,confirm_estimator,confirm_objective_pct,"
                    "confirm_worst_pct,pareto,recommended\n";
  const std::vector<int> front = paretoFront(report);
  for (size_t i = 0; i < report.results.size(); ++i) {
    const DesignResult& r = report.results[i];
    csv += fmt::format("\"{}\",{},{:.3f},{:.1f},{},{},{},{:.3f},{:.3f},{},{},{},{},{:.3f},{:.3f},{},{}\n", r.label,
                       r.screen.feasible ? 1 : 0, r.screen.power_w, r.screen.mass_g, r.screen.runs, r.screen.failed,
                       r.screen.estimator, r.screen.objective_pct, r.screen.worst_pct, r.confirmed ? 1 : 0, r.confirm.runs,
                       r.confirm.failed, r.confirm.estimator, r.confirm.objective_pct, r.confirm.worst_pct,
                       std::count(front.begin(), front.end(), int(i)) ? 1 : 0, report.best == int(i) ? 1 : 0);
  }
  return csv;
}

}  // namespace tunnelsim::sim
