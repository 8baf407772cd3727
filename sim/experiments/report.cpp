#include "sim/experiments/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace tunnelsim::sim {

namespace {

double number(const nlohmann::json& j, const char* section, const char* key) {
  return j.contains(section) && j[section].contains(key) ? j[section][key].get<double>() : 0.0;
}

/// A run's labels as "axis=label" joined, for the axes named.
std::string labelText(const nlohmann::json& run, const std::vector<std::string>& axes) {
  std::string text;
  for (const std::string& a : axes) {
    if (!run["labels"].contains(a)) continue;
    text += (text.empty() ? "" : ", ") + run["labels"][a].get<std::string>();
  }
  return text;
}

struct AlgorithmScore {
  std::string name;
  std::vector<double> errors_pct;
  double meanAbs() const {
    double s = 0;
    for (double e : errors_pct) s += std::abs(e);
    return errors_pct.empty() ? 0 : s / errors_pct.size();
  }
  double spread() const {
    if (errors_pct.size() < 2) return 0;
    double m = 0, v = 0;
    for (double e : errors_pct) m += e / errors_pct.size();
    for (double e : errors_pct) v += (e - m) * (e - m) / (errors_pct.size() - 1);
    return std::sqrt(v);
  }
  double worst() const {
    double w = 0;
    for (double e : errors_pct) w = std::abs(e) > std::abs(w) ? e : w;
    return w;
  }
};

struct Condition {
  std::string name;
  std::map<std::string, std::string> labels;  ///< the condition's axes
  std::map<std::string, AlgorithmScore> algorithms;
  RunDiagnostics mean;
  int runs = 0, failed = 0;
  std::vector<const AlgorithmScore*> ranked() const {
    std::vector<const AlgorithmScore*> r;
    for (const auto& [n, a] : algorithms) r.push_back(&a);
    std::stable_sort(r.begin(), r.end(), [](auto* a, auto* b) { return a->meanAbs() < b->meanAbs(); });
    return r;
  }
};

void accumulate(RunDiagnostics& sum, const RunDiagnostics& d, double w) {
  sum.valid_frame_fraction += w * d.valid_frame_fraction;
  sum.mean_quality += w * d.mean_quality;
  sum.rotation_share += w * d.rotation_share;
  sum.lidar_no_return += w * d.lidar_no_return;
  sum.surface_speed_mps += w * d.surface_speed_mps;
  sum.mean_speed_mps += w * d.mean_speed_mps;
  sum.module_power_w += w * d.module_power_w;
  sum.module_mass_g += w * d.module_mass_g;
}

/// The module's power and mass, "—" for runs from before result.json reported them.
std::string moduleText(const RunDiagnostics& d) {
  return d.module_mass_g > 0 ? fmt::format("{:.1f} W, {:.0f} g", d.module_power_w, d.module_mass_g) : "—";
}

std::string score(const AlgorithmScore& a) {
  return fmt::format("{:.1f} % (± {:.1f}, worst {:+.1f})", a.meanAbs(), a.spread(), a.worst());
}

}  // namespace

RunDiagnostics diagnosticsOf(const nlohmann::json& r) {
  return {number(r, "flow", "valid_frame_fraction"), number(r, "flow", "mean_quality"),
          number(r, "flow", "rotation_share"),       number(r, "lidar", "no_return_fraction"),
          number(r, "view", "surface_speed_mps"),    number(r, "view", "mean_speed_mps"),
          number(r, "module", "power_w"),            number(r, "module", "mass_g")};
}

RunDiagnostics meanDiagnostics(const std::vector<RunDiagnostics>& runs) {
  RunDiagnostics mean;
  for (const RunDiagnostics& d : runs) accumulate(mean, d, 1.0 / runs.size());
  return mean;
}

std::string dominantReason(const RunDiagnostics& d) {
  // Each mechanism's share of the distance it can spoil: the view's own motion against the
  // flight's, the frames the firmware rejects, the rotation in the flow, the lidar pulses
  // lost (half weight: the last range stands in for them).
  std::vector<std::pair<double, std::string>> reasons = {
      {std::abs(d.surface_speed_mps) / std::max(d.mean_speed_mps, 0.05),
       fmt::format("the view is water moving at {:+.2f} m/s against the flight's {:.2f} m/s: the flow measures the flight relative to it",
                   d.surface_speed_mps, d.mean_speed_mps)},
      {1.0 - d.valid_frame_fraction,
       fmt::format("{:.0f} % of the frames fail the firmware's tests (too little texture or light)", 100 * (1 - d.valid_frame_fraction))},
      {d.rotation_share, fmt::format("rotation is {:.0f} % of the flow (travel to an uncompensated algorithm)", 100 * d.rotation_share)},
      {0.5 * d.lidar_no_return, fmt::format("the lidar loses {:.0f} % of its pulses", 100 * d.lidar_no_return)},
  };
  const auto top = std::max_element(reasons.begin(), reasons.end());
  if (top->first < 0.05) return fmt::format("the flow's own steps and noise (mean quality {:.0f})", d.mean_quality);
  return top->second;
}

Report makeReport(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs) {
  if (!spec.report_algorithm_axes) return {};
  const std::vector<std::string>& algorithm_axes = *spec.report_algorithm_axes;
  std::vector<std::string> condition_axes;
  // Named variants (different modules, say) are conditions too, unless named an algorithm axis.
  const bool named_variants = spec.variants.size() > 1 || !spec.variants.front().name.empty();
  if (named_variants && std::find(algorithm_axes.begin(), algorithm_axes.end(), "variant") == algorithm_axes.end()) {
    condition_axes.push_back("variant");
  }
  for (const BatchAxis& a : spec.axes) {
    if (a.name != "seed" && std::find(algorithm_axes.begin(), algorithm_axes.end(), a.name) == algorithm_axes.end()) {
      condition_axes.push_back(a.name);
    }
  }
  std::vector<const nlohmann::json*> ordered;
  for (const auto& [id, j] : runs) ordered.push_back(&j);
  std::sort(ordered.begin(), ordered.end(), [](auto* a, auto* b) { return (*a)["index"] < (*b)["index"]; });
  std::vector<Condition> conditions;
  std::map<std::string, size_t> by_name;
  for (const nlohmann::json* run : ordered) {
    const std::string name = labelText(*run, condition_axes);
    if (!by_name.count(name)) {
      by_name[name] = conditions.size();
      Condition c;
      c.name = name;
      for (const std::string& a : condition_axes) c.labels[a] = (*run)["labels"].value(a, "");
      conditions.push_back(c);
    }
    Condition& c = conditions[by_name[name]];
    ++c.runs;
    if (!run->contains("result")) {
      ++c.failed;
      continue;
    }
    const nlohmann::json& r = (*run)["result"];
    const std::string variant = labelText(*run, algorithm_axes);
    for (const auto& [estimator, s] : r["estimators"].items()) {
      const std::string algorithm = variant.empty() ? estimator : estimator + " (" + variant + ")";
      c.algorithms[algorithm].name = algorithm;
      c.algorithms[algorithm].errors_pct.push_back(s["error_pct"].get<double>());
    }
    accumulate(c.mean, diagnosticsOf(r), 1.0);
  }
  for (Condition& c : conditions) {
    const int ok = c.runs - c.failed;
    if (ok > 0) {
      const RunDiagnostics sum = c.mean;
      c.mean = {};
      accumulate(c.mean, sum, 1.0 / ok);
    }
  }

  Report out;
  std::string& md = out.markdown;
  md += "# Recommendation report\n\n";
  md += fmt::format("{} conditions ({}), each algorithm's |error| in % of the distance flown: mean over the "
                    "seeds (± spread, worst signed). The reason is the mechanism the runs' own diagnostics "
                    "make largest.\n\n",
                    conditions.size(), fmt::join(condition_axes, " × "));
  md += "| condition | best | its error | runner-up | worst | its error | dominant reason | module |\n"
        "|---|---|---|---|---|---|---|---|\n";
  out.csv = "condition,algorithm,rank,mean_abs_error_pct,spread_pct,worst_pct,runs,valid_frame_fraction,mean_quality,"
            "rotation_share,lidar_no_return_fraction,surface_speed_mps,mean_speed_mps,module_power_w,module_mass_g\n";
  std::map<std::string, std::vector<double>> overall;  // algorithm -> mean |error| per condition
  std::map<std::string, int> wins;
  for (const Condition& c : conditions) {
    const auto ranked = c.ranked();
    if (ranked.empty()) {
      md += fmt::format("| {} | — | all {} runs failed | | | | | |\n", c.name, c.failed);
      continue;
    }
    ++wins[ranked.front()->name];
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", c.name, ranked.front()->name, score(*ranked.front()),
                      ranked.size() > 1 ? ranked[1]->name : "—", ranked.back()->name, score(*ranked.back()),
                      dominantReason(c.mean), moduleText(c.mean));
    for (size_t k = 0; k < ranked.size(); ++k) {
      const AlgorithmScore& a = *ranked[k];
      overall[a.name].push_back(a.meanAbs());
      out.csv += fmt::format("\"{}\",{},{},{:.3f},{:.3f},{:.3f},{},{:.4f},{:.2f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.1f}\n",
                             c.name, a.name, k + 1, a.meanAbs(), a.spread(), a.worst(), a.errors_pct.size(),
                             c.mean.valid_frame_fraction, c.mean.mean_quality, c.mean.rotation_share,
                             c.mean.lidar_no_return, c.mean.surface_speed_mps, c.mean.mean_speed_mps,
                             c.mean.module_power_w, c.mean.module_mass_g);
    }
  }

  // Overall: the algorithm with the lowest mean |error| over every condition, then each factor's
  // labels under it.
  std::string best;
  double best_mean = INFINITY;
  for (const auto& [name, values] : overall) {
    double m = 0;
    for (double v : values) m += v / values.size();
    if (values.size() == conditions.size() && m < best_mean) std::tie(best, best_mean) = std::tie(name, m);
  }
  if (best.empty()) return out;
  md += fmt::format("\n**Overall:** {} has the lowest mean |error| over all conditions, {:.1f} %, and is best in "
                    "{} of {}.\n\n",
                    best, best_mean, wins[best], conditions.size());
  md += fmt::format("With {}, factor by factor (each label's mean |error| over the conditions that have it):\n\n", best);
  for (const std::string& axis : condition_axes) {
    std::map<std::string, std::pair<double, int>> per_label;
    for (const Condition& c : conditions) {
      if (!c.algorithms.count(best)) continue;
      auto& [sum, n] = per_label[c.labels.at(axis)];
      sum += c.algorithms.at(best).meanAbs();
      ++n;
    }
    std::vector<std::pair<double, std::string>> sorted;
    for (const auto& [label, sn] : per_label) sorted.push_back({sn.first / sn.second, label});
    std::sort(sorted.begin(), sorted.end());
    std::string line;
    for (const auto& [v, label] : sorted) line += fmt::format("{}{} {:.1f} %", line.empty() ? "" : " < ", label, v);
    md += fmt::format("- **{}**: {}\n", axis, line);
  }
  md += "\n## Every algorithm, condition by condition\n";
  for (const Condition& c : conditions) {
    md += fmt::format("\n### {}\n\n{} runs{}; valid frames {:.0f} %, mean quality {:.0f}, rotation {:.0f} % of the flow, "
                      "lidar no-return {:.0f} %, surface {:+.2f} m/s under a {:.2f} m/s flight; module {}.\n\n",
                      c.name, c.runs, c.failed ? fmt::format(" ({} failed)", c.failed) : "",
                      100 * c.mean.valid_frame_fraction, c.mean.mean_quality, 100 * c.mean.rotation_share,
                      100 * c.mean.lidar_no_return, c.mean.surface_speed_mps, c.mean.mean_speed_mps,
                      moduleText(c.mean));
    md += "| rank | algorithm | mean |error| | spread | worst |\n|---|---|---|---|---|\n";
    const auto ranked = c.ranked();
    for (size_t k = 0; k < ranked.size(); ++k) {
      md += fmt::format("| {} | {} | {:.1f} % | {:.1f} | {:+.1f} % |\n", k + 1, ranked[k]->name, ranked[k]->meanAbs(),
                        ranked[k]->spread(), ranked[k]->worst());
    }
  }
  return out;
}

}  // namespace tunnelsim::sim
