#include "sim/experiments/tune.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/config/scenario_yaml.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

// ---- scoring -----------------------------------------------------------------------------

bool isExternal(const estimator::EstimatorsOptions& options, const std::string& name) {
  return options.external.count(name) > 0;
}

YAML::Node estimatorSection(YAML::Node estimators, const std::string& name, bool external) {
  return external ? estimators["external"][name]["options"] : estimators[name];
}

estimator::EstimatorsOptions tunedOptions(const TuneSpec& spec, const std::vector<std::string>& values) {
  estimator::EstimatorsOptions options;
  if (spec.base.IsMap()) readEstimators(spec.base, spec.file, options);
  YAML::Node block(YAML::NodeType::Map);  // a node of its own, which the section below shares
  YAML::Node section = estimatorSection(block, spec.estimator, isExternal(options, spec.estimator));
  for (size_t i = 0; i < spec.parameters.size(); ++i) section[spec.parameters[i].key] = values[i];
  readEstimators(block, spec.file + " (parameters)", options);
  return options;
}

double runValue(const TuneSpec& spec, const estimator::EstimatorsOptions& options, const StoredRun& run) {
  const auto e = estimator::makeEstimator(spec.estimator, options);
  const estimator::Score s = estimator::score(estimator::runEstimator(*e, run.log, run.extra_logs), run.truth);
  return spec.value == "error_m" ? s.error_m : spec.value == "rmse_m" ? s.rmse_m : s.error_pct;
}

double statistic(TuneStatistic s, std::vector<double> values) {
  if (values.empty()) return 0.0;
  for (double& v : values) v = std::abs(v);
  std::sort(values.begin(), values.end());
  switch (s) {
    case TuneStatistic::MaxAbs: return values.back();
    case TuneStatistic::P90Abs: {
      // Linear interpolation between order statistics, as numpy's default percentile.
      const double rank = 0.9 * (values.size() - 1);
      const size_t lo = static_cast<size_t>(rank);
      const size_t hi = std::min(lo + 1, values.size() - 1);
      return values[lo] + (rank - lo) * (values[hi] - values[lo]);
    }
    case TuneStatistic::MeanAbs: break;
  }
  double sum = 0;
  for (double v : values) sum += v;
  return sum / values.size();
}

// ---- the search --------------------------------------------------------------------------

namespace {

/// A number as a YAML scalar that reads back to the same double.
std::string scalar(double v) { return fmt::format("{}", v); }

struct Search {
  const TuneSpec& spec;
  const std::vector<StoredRun>& runs;
  size_t estimator_runs = 0;

  double objective(const std::vector<std::string>& values, const std::vector<size_t>& subset) {
    const estimator::EstimatorsOptions options = tunedOptions(spec, values);
    std::vector<double> v;
    for (size_t i : subset) v.push_back(runValue(spec, options, runs[i]));
    estimator_runs += subset.size();
    return statistic(spec.statistic, v);
  }

  /// The best setting on `subset`: the grid, then Nelder–Mead on the continuous parameters.
  TuneSetting best(const std::vector<size_t>& subset, std::vector<TuneSetting>* evaluated) {
    TuneSetting best;
    best.objective = std::numeric_limits<double>::infinity();
    auto consider = [&](const std::vector<std::string>& values) {
      TuneSetting s{values, objective(values, subset)};
      if (evaluated) evaluated->push_back(s);
      if (s.objective < best.objective) best = s;  // the first of equals: deterministic
      return s.objective;
    };
    std::vector<size_t> at(spec.parameters.size(), 0);
    for (;;) {
      std::vector<std::string> values;
      for (size_t i = 0; i < at.size(); ++i) values.push_back(spec.parameters[i].grid[at[i]]);
      consider(values);
      size_t i = 0;
      while (i < at.size() && ++at[i] == spec.parameters[i].grid.size()) at[i++] = 0;
      if (i == at.size()) break;
    }
    refine(best, consider);
    return best;
  }

  template <class F>
  void refine(const TuneSetting& from, F&& consider) {
    std::vector<size_t> free;
    for (size_t i = 0; i < spec.parameters.size(); ++i) if (spec.parameters[i].continuous) free.push_back(i);
    if (free.empty() || spec.evaluations == 0) return;
    const std::vector<std::string> start = from.values;
    auto toSearch = [&](size_t i, double v) { return spec.parameters[i].log ? std::log(v) : v; };
    auto fromSearch = [&](size_t i, double u) { return spec.parameters[i].log ? std::exp(u) : u; };
    std::vector<double> x, lo, hi, step;
    for (size_t i : free) {
      const TuneParameter& p = spec.parameters[i];
      lo.push_back(toSearch(i, p.min));
      hi.push_back(toSearch(i, p.max));
      x.push_back(std::clamp(toSearch(i, std::stod(start[i])), lo.back(), hi.back()));
      step.push_back((hi.back() - lo.back()) / 8);
    }
    struct Context {
      std::function<double(const std::vector<double>&)> f;
    } context{[&](const std::vector<double>& u) {
      std::vector<std::string> values = start;
      for (size_t k = 0; k < free.size(); ++k) values[free[k]] = scalar(fromSearch(free[k], u[k]));
      return consider(values);
    }};
    nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(free.size()));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_initial_step(step);
    opt.set_maxeval(spec.evaluations);
    opt.set_xtol_rel(1e-4);
    opt.set_min_objective(
        [](const std::vector<double>& u, std::vector<double>&, void* data) {
          return static_cast<Context*>(data)->f(u);
        },
        &context);
    double fx = 0;
    try {
      opt.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      // converged as far as doubles allow: the best point seen stands
    }
  }
};

std::string foldLabel(const TuneSpec& spec, const std::vector<StoredRun>& runs) {
  if (!spec.fold_by.empty()) return spec.fold_by;
  for (const auto& [axis, label] : runs.front().labels) {
    std::set<std::string> values;
    for (const StoredRun& r : runs) values.insert(r.labels.count(axis) ? r.labels.at(axis) : "");
    if (values.size() >= 2) return axis;
  }
  return "";
}

std::vector<std::string> baseValues(const TuneSpec& spec) {
  estimator::EstimatorsOptions options;
  if (spec.base.IsMap()) readEstimators(spec.base, spec.file, options);
  const YAML::Node section = estimatorSection(estimatorsYaml(options), spec.estimator, isExternal(options, spec.estimator));
  std::vector<std::string> values;
  for (const TuneParameter& p : spec.parameters) values.push_back(section[p.key].Scalar());
  return values;
}

}  // namespace

TuneReport tune(const TuneSpec& spec, const std::vector<StoredRun>& runs, const TuneOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& line) {
    if (options.log) options.log(line);
  };
  Search search{spec, runs};
  TuneReport report;
  std::vector<size_t> all(runs.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;

  report.base.values = baseValues(spec);
  report.base.objective = search.objective(report.base.values, all);
  say(fmt::format("tuning {} on {} runs: the start scores {:.4g}", spec.estimator, runs.size(), report.base.objective));
  report.best = search.best(all, &report.evaluated);
  say(fmt::format("tuned on every run: {:.4g} after {} settings", report.best.objective, report.evaluated.size()));
  const estimator::EstimatorsOptions base = tunedOptions(spec, report.base.values);
  const estimator::EstimatorsOptions best = tunedOptions(spec, report.best.values);
  for (const StoredRun& r : runs) {
    report.base_value[r.id] = runValue(spec, base, r);
    report.best_value[r.id] = runValue(spec, best, r);
  }

  report.fold_by = foldLabel(spec, runs);
  std::map<std::string, std::vector<size_t>> by_label;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto it = runs[i].labels.find(report.fold_by);
    if (it == runs[i].labels.end()) {
      throw ConfigError({{spec.file, 0, "folds.by", fmt::format("run '{}' has no label '{}'", runs[i].id, report.fold_by)}});
    }
    by_label[it->second].push_back(i);
  }
  if (by_label.size() >= 2) {
    std::vector<double> held_out;
    for (const auto& [label, test] : by_label) {
      std::vector<size_t> train;
      for (size_t i : all) if (runs[i].labels.at(report.fold_by) != label) train.push_back(i);
      TuneFold fold{label, train.size(), test.size(), search.best(train, nullptr), 0, 0};
      const estimator::EstimatorsOptions tuned = tunedOptions(spec, fold.best.values);
      std::vector<double> fold_values, base_values;
      for (size_t i : test) {
        fold_values.push_back(report.held_out_value[runs[i].id] = runValue(spec, tuned, runs[i]));
        base_values.push_back(report.base_value[runs[i].id]);
        held_out.push_back(fold_values.back());
      }
      fold.held_out = statistic(spec.statistic, fold_values);
      fold.base_held_out = statistic(spec.statistic, base_values);
      say(fmt::format("fold {} = {}: held out {:.4g} (start {:.4g})", report.fold_by, label, fold.held_out, fold.base_held_out));
      report.folds.push_back(std::move(fold));
    }
    report.held_out = statistic(spec.statistic, held_out);
  }
  report.estimator_runs = search.estimator_runs + 2 * runs.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

// ---- reports -----------------------------------------------------------------------------

namespace {

/// A value for a table: numbers with a fraction to four significant digits, the rest as written.
std::string shown(const std::string& v) {
  if (v.find_first_of(".eE") == std::string::npos) return v;
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return fmt::format("{:.4g}", d);
  } catch (const std::exception&) {
  }
  return v;
}

std::string settingText(const TuneSpec& spec, const TuneSetting& s) {
  std::string out;
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    out += fmt::format("{}{}: {}", i ? ", " : "", spec.parameters[i].key, shown(s.values[i]));
  }
  return out;
}

const char* statisticName(TuneStatistic s) {
  return s == TuneStatistic::MaxAbs ? "max" : s == TuneStatistic::P90Abs ? "90th percentile of" : "mean";
}

}  // namespace

std::string tuneMarkdown(const TuneSpec& spec, const TuneReport& report, const std::vector<StoredRun>& runs) {
  const std::string objective = fmt::format("{} |{}|", statisticName(spec.statistic), spec.value);
  std::string md = fmt::format("# Tuning `{}` on {} ({} runs)\n\n", spec.estimator, spec.runs_dir, runs.size());
  md += fmt::format("Objective: the {} over the runs. The search: a grid of {} settings, then Nelder–Mead on the "
                    "continuous parameters (at most {} evaluations). {} estimator passes over a log in {:.2f} s "
                    "({:.0f} a second).\n\n",
                    objective, report.evaluated.empty() ? 0 : report.evaluated.size(), spec.evaluations,
                    report.estimator_runs, report.seconds, report.estimator_runs / std::max(report.seconds, 1e-9));
  md += "| parameter | start | tuned on every run |\n|---|---|---|\n";
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    md += fmt::format("| {} | {} | {} |\n", spec.parameters[i].key, shown(report.base.values[i]), shown(report.best.values[i]));
  }
  md += fmt::format("| **{} (every run, in-sample)** | {:.3f} | {:.3f} |\n\n", objective, report.base.objective,
                    report.best.objective);
  if (report.folds.empty()) {
    md += "No held-out score: the runs have no label with two or more values to fold by.\n";
    return md;
  }
  md += fmt::format("## Held out: k-fold by `{}`\n\nEach fold is tuned on the other folds' runs and scored on its own, "
                    "which it never saw: what a setting is worth on the next tunnel.\n\n", report.fold_by);
  md += fmt::format("| held out: {} | runs tuned on | runs scored | setting tuned on the others | start | held out |\n"
                    "|---|---|---|---|---|---|\n", report.fold_by);
  for (const TuneFold& f : report.folds) {
    md += fmt::format("| {} | {} | {} | {} | {:.3f} | {:.3f} |\n", f.label, f.train_runs, f.test_runs,
                      settingText(spec, f.best), f.base_held_out, f.held_out);
  }
  md += fmt::format("| **every run** | | | | **{:.3f}** | **{:.3f}** |\n\n", report.base.objective, report.held_out);
  md += fmt::format("## Per run ({})\n\n| run | start | tuned on every run (in-sample) | held out |\n|---|---|---|---|\n",
                    spec.value);
  for (const StoredRun& r : runs) {
    const auto held = report.held_out_value.find(r.id);
    md += fmt::format("| {} | {:+.3f} | {:+.3f} | {} |\n", r.id, report.base_value.at(r.id), report.best_value.at(r.id),
                      held == report.held_out_value.end() ? "" : fmt::format("{:+.3f}", held->second));
  }
  return md;
}

std::string bestYaml(const TuneSpec& spec, const TuneReport& report) {
  const estimator::EstimatorsOptions best = tunedOptions(spec, report.best.values);
  const bool external = isExternal(best, spec.estimator);
  YAML::Node estimators(YAML::NodeType::Map);  // a node of its own, which the section below shares
  // An external one's whole entry, so that the block names the program it tunes.
  if (external) estimators["external"][spec.estimator] = estimatorsYaml(best)["external"][spec.estimator];
  YAML::Node section = estimatorSection(estimators, spec.estimator, external);
  for (size_t i = 0; i < spec.parameters.size(); ++i) section[spec.parameters[i].key] = YAML::Load(report.best.values[i]);
  YAML::Node root;
  root["estimators"] = estimators;
  YAML::Emitter out;
  out << root;
  return fmt::format("# tunnelsim tune {}: {} tuned on {} runs ({} |{}| {:.3f}; held out {:.3f}; start {:.3f}).\n"
                     "# Paste into a scenario, or keep it as its estimators: block.\n{}\n",
                     spec.file, spec.estimator, report.base_value.size(), statisticName(spec.statistic), spec.value,
                     report.best.objective, report.held_out, report.base.objective, out.c_str());
}

std::string evaluationsCsv(const TuneSpec& spec, const TuneReport& report) {
  std::string csv;
  for (const TuneParameter& p : spec.parameters) csv += p.key + ",";
  csv += "objective\n";
  for (const TuneSetting& s : report.evaluated) {
    for (const std::string& v : s.values) csv += v + ",";
    csv += fmt::format("{}\n", s.objective);
  }
  return csv;
}

}  // namespace tunnelsim::sim
