#include "sim/experiments/fit.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "sim/config/binder.hpp"
#include "sim/random.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

/// axis -> labels, checked against the batch's axes.
std::map<std::string, std::vector<std::string>> labelSets(const YAML::Node& n, const std::string& where,
                                                          const BatchSpec& b, IssueList& p) {
  std::map<std::string, std::vector<std::string>> out;
  if (!n) return out;
  if (!n.IsMap()) {
    p.add(n, where, "expected {axis name: [labels]}");
    return out;
  }
  for (const auto& kv : n) {
    const std::string axis = kv.first.as<std::string>();
    const BatchAxis* a = findAxis(b, axis);
    if (!a) {
      p.add(kv.first, where + "." + axis, "not the name of a matrix axis of the batch");
      continue;
    }
    std::vector<std::string> labels;
    if (kv.second.IsSequence()) {
      for (const YAML::Node& l : kv.second) labels.push_back(l.as<std::string>());
    } else if (kv.second.IsScalar()) {
      labels.push_back(kv.second.as<std::string>());
    }
    for (const std::string& l : labels) {
      if (std::find(a->labels.begin(), a->labels.end(), l) == a->labels.end())
        p.add(kv.second, where + "." + axis, fmt::format("'{}' is not a label of axis '{}'", l, axis));
    }
    out[axis] = labels;
  }
  return out;
}

/// Keeps only the listed labels of each named axis.
void restrictAxes(BatchSpec& b, const std::map<std::string, std::vector<std::string>>& only) {
  for (BatchAxis& a : b.axes) {
    const auto it = only.find(a.name);
    if (it == only.end()) continue;
    // New nodes, moved in: assigning one YAML::Node to another writes through to the node
    // both refer to, which would rewrite the values of every copy of the batch.
    std::vector<std::string> labels;
    std::vector<YAML::Node> values;
    for (size_t i = 0; i < a.labels.size(); ++i) {
      if (std::find(it->second.begin(), it->second.end(), a.labels[i]) == it->second.end()) continue;
      labels.push_back(a.labels[i]);
      values.push_back(YAML::Clone(a.values[i]));
    }
    a.labels = std::move(labels);
    a.values = std::move(values);
  }
}

void addOverride(BatchSpec& b, const std::string& key, const YAML::Node& value) {
  for (BatchVariant& v : b.variants) v.overrides.emplace_back(key, value);
}

FitParameter parseParameter(const YAML::Node& n, size_t i, const BatchSpec& b, IssueList& p) {
  FitParameter fp;
  const std::string where = fmt::format("parameters[{}]", i);
  if (!n.IsMap() || !n["key"] || !n["start"] || !n["min"] || !n["max"] || !n["step"]) {
    p.add(n, where, "expected {key, start, min, max, step, log: optional, affects: optional}");
    return fp;
  }
  p.unknownKeys(n, {"key", "start", "min", "max", "step", "log", "affects"}, where);
  try {
    fp.key = n["key"].as<std::string>();
    fp.start = n["start"].as<double>();
    fp.min = n["min"].as<double>();
    fp.max = n["max"].as<double>();
    fp.step = n["step"].as<double>();
    fp.log = n["log"] && n["log"].as<bool>();
  } catch (const YAML::Exception&) {
    p.add(n, where, "expected a key path and numbers for start, min, max and step, true/false for log");
    return fp;
  }
  if (!(fp.min <= fp.start && fp.start <= fp.max)) p.add(n["start"], where + ".start", "expected min <= start <= max");
  if (fp.log && !(fp.min > 0)) p.add(n["min"], where + ".min", "a log parameter needs min > 0");
  if (fp.log ? !(fp.step > 1) : !(fp.step > 0))
    p.add(n["step"], where + ".step", fp.log ? "a log parameter's step is a factor > 1" : "expected step > 0");
  fp.affects = labelSets(n["affects"], where + ".affects", b, p);
  return fp;
}

// ---- the search, in step units: x = (value − start) / step, or log(value / start) / log(step) ----

double toValue(const FitParameter& p, double x) {
  return p.log ? p.start * std::pow(p.step, x) : p.start + x * p.step;
}
double toUnits(const FitParameter& p, double v) {
  return p.log ? std::log(v / p.start) / std::log(p.step) : (v - p.start) / p.step;
}

std::string valueText(double v) { return fmt::format("{:.6g}", v); }

class Evaluator {
 public:
  Evaluator(const FitSpec& spec, const FitOptions& o) : spec_(spec), o_(o) {}

  /// The cells at `values`; with `affects`, only the runs it names are made, the other cells
  /// are taken from `others` (they cannot see the change).
  FitPoint at(const std::vector<double>& values, const std::map<std::string, std::vector<std::string>>* affects = nullptr,
              const FitPoint* others = nullptr) {
    BatchSpec b = spec_.batch;
    std::string text;
    for (size_t k = 0; k < values.size(); ++k) {
      addOverride(b, spec_.parameters[k].key, YAML::Node(valueText(values[k])));
      text += spec_.parameters[k].key + "=" + valueText(values[k]) + ";";
    }
    if (affects) restrictAxes(b, *affects);
    const std::string dir = (fs::path(o_.out_dir) / "points" / fmt::format("{:016x}", streamSeed(0, text))).string();
    const std::map<std::string, nlohmann::json> runs = runSearchPoint(b, dir, o_.jobs, o_.cancel, runs_);

    FitPoint point;
    point.values = values;
    auto has = [](const BatchAxis* axis, const std::string& label) {
      return std::count(axis->labels.begin(), axis->labels.end(), label) > 0;
    };
    const BatchAxis* rows = findAxis(b, b.table_rows);
    const BatchAxis* cols = findAxis(b, b.table_columns);
    const BatchAxis* fit_rows = findAxis(spec_.batch, b.table_rows);
    const BatchAxis* fit_cols = findAxis(spec_.batch, b.table_columns);
    for (const auto& [row, columns] : spec_.batch.reference->cells) {
      for (const auto& [col, reference] : columns) {
        if (!has(fit_rows, row) || !has(fit_cols, col)) continue;  // outside the fit's `only`
        FitCell cell{row, col, reference};
        if (!(has(rows, row) && has(cols, col)) && others) {
          for (const FitCell& c : others->cells)
            if (c.row == row && c.column == col) cell = c;
        } else {
          const CellValues v = cellValues(b, runs, {{rows->name, row}, {cols->name, col}}, b.reference->estimator);
          cell.simulated_m = v.mean();
          cell.spread_m = v.spread();
          cell.runs = v.values_m.size();
          cell.failed = v.failed;
        }
        cell.held_out = o_.held_out == row + " / " + col;
        point.cells.push_back(cell);
      }
    }
    return point;
  }

  size_t runs() const { return runs_; }

 private:
  const FitSpec& spec_;
  const FitOptions& o_;
  size_t runs_ = 0;
};

Eigen::VectorXd residuals(const FitPoint& p) {
  Eigen::VectorXd r(p.cells.size());
  for (size_t i = 0; i < p.cells.size(); ++i) r[i] = p.cells[i].held_out ? 0.0 : p.cells[i].residual();
  return r;
}

bool acceptable(const FitSpec& spec, const FitPoint& p) {
  return p.worst() <= spec.tolerance_m && orderingViolations(p.cells, spec.ordering_margin_m).empty();
}

std::string describe(const FitSpec& spec, const FitPoint& p) {
  std::string values;
  for (size_t k = 0; k < p.values.size(); ++k)
    values += fmt::format("{}{}={}", k ? ", " : "", spec.parameters[k].key, valueText(p.values[k]));
  return fmt::format("cost {:.2f} m², worst {:.2f} m  [{}]", p.cost(), p.worst(), values);
}

}  // namespace

static FitSpec loadFitUnchecked(const std::string& path) {
  IssueList p{path, {}};
  const YAML::Node root = loadYamlFile(path, "fit file");
  if (!root.IsMap()) throw ConfigError({{path, 1, "", "expected a map of fit keys"}});
  p.unknownKeys(root, {"batch", "overrides", "only", "tolerance_m", "ordering_margin_m", "iterations", "parameters"}, "");
  FitSpec spec;
  spec.file = path;
  if (!root["batch"] || !root["batch"].IsScalar()) {
    p.add(root, "batch", "missing: name the batch file whose reference is fitted");
    throw ConfigError(p.issues);
  }
  spec.batch = loadBatch((fs::path(path).parent_path() / root["batch"].as<std::string>()).lexically_normal().string());
  if (!spec.batch.reference) p.add(root["batch"], "batch", "the batch has no reference table to fit to");
  if (!findAxis(spec.batch, spec.batch.table_rows) || !findAxis(spec.batch, spec.batch.table_columns))
    p.add(root["batch"], "batch", "the batch has no table (rows and columns) to compare with its reference");
  if (const YAML::Node o = root["overrides"]) {
    if (!o.IsMap()) p.add(o, "overrides", "expected a map of key paths to values");
    else
      for (const auto& kv : o) addOverride(spec.batch, kv.first.as<std::string>(), kv.second);
  }
  const auto only = labelSets(root["only"], "only", spec.batch, p);
  try {
    if (root["tolerance_m"]) spec.tolerance_m = root["tolerance_m"].as<double>();
    if (root["ordering_margin_m"]) spec.ordering_margin_m = root["ordering_margin_m"].as<double>();
    if (root["iterations"]) spec.iterations = root["iterations"].as<int>();
  } catch (const YAML::Exception&) {
    p.add(root, "tolerance_m", "expected numbers for tolerance_m, ordering_margin_m and iterations");
  }
  const YAML::Node params = root["parameters"];
  if (!params || !params.IsSequence() || params.size() == 0) {
    p.add(params ? params : root, "parameters", "expected a non-empty list of parameters");
  } else {
    for (size_t i = 0; i < params.size(); ++i) spec.parameters.push_back(parseParameter(params[i], i, spec.batch, p));
  }
  restrictAxes(spec.batch, only);  // after the parameters: `affects` may name labels `only` leaves out
  if (!p.issues.empty()) throw ConfigError(p.issues);
  return spec;
}

double FitPoint::cost() const {
  double c = 0;
  for (const FitCell& cell : cells) c += cell.held_out ? 0.0 : cell.residual() * cell.residual();
  return c;
}

double FitPoint::worst() const {
  double w = 0;
  for (const FitCell& cell : cells) w = std::max(w, cell.held_out ? 0.0 : std::abs(cell.residual()));
  return w;
}

std::vector<std::string> orderingViolations(const std::vector<FitCell>& cells, double margin_m) {
  std::vector<std::string> out;
  for (const FitCell& a : cells) {
    for (const FitCell& b : cells) {
      if (a.held_out || b.held_out || a.row != b.row || !(a.reference_m + margin_m < b.reference_m)) continue;
      if (!(a.simulated_m < b.simulated_m)) {
        out.push_back(fmt::format("{}: {} ({:.2f}) should be below {} ({:.2f})", a.row, a.column, a.simulated_m,
                                  b.column, b.simulated_m));
      }
    }
  }
  return out;
}

Eigen::VectorXd levenbergMarquardtStep(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, double lambda) {
  const Eigen::MatrixXd A = J.transpose() * J;
  Eigen::MatrixXd damped = A;
  // Marquardt's scaling by the diagonal, but never below a tenth of the mean diagonal: a
  // parameter the cells barely see (its column is finite-difference noise) must not take the
  // largest step. The last floor keeps a parameter no cell sees where it is.
  const double mean_diag = A.diagonal().mean();
  const double floor = 1e-9 * std::max(A.diagonal().maxCoeff(), 1e-12);
  for (Eigen::Index k = 0; k < A.rows(); ++k) damped(k, k) += lambda * std::max(A(k, k), 0.1 * mean_diag) + floor;
  return damped.ldlt().solve(-J.transpose() * r);
}

FitReport fit(const FitSpec& spec, const FitOptions& o) {
  auto say = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  Evaluator eval(spec, o);
  const size_t P = spec.parameters.size();
  FitReport report;
  std::vector<double> x(P, 0.0), lo(P), hi(P);
  for (size_t k = 0; k < P; ++k) {
    lo[k] = toUnits(spec.parameters[k], spec.parameters[k].min);
    hi[k] = toUnits(spec.parameters[k], spec.parameters[k].max);
    x[k] = std::clamp(k % 2 ? -o.start_offset_steps : o.start_offset_steps, lo[k], hi[k]);
  }
  auto values = [&](const std::vector<double>& xs) {
    std::vector<double> v(P);
    for (size_t k = 0; k < P; ++k) v[k] = toValue(spec.parameters[k], xs[k]);
    return v;
  };
  try {
    FitPoint current = eval.at(values(x));
    report.start = report.best = current;
    say("start: " + describe(spec, current));
    double lambda = 0.1;
    // Cross-validating, the search does not stop at the tolerance: the other cells set the
    // parameters as far as the iterations take them.
    const bool stop_when_acceptable = o.held_out.empty();
    for (int it = 0; it < spec.iterations && !(stop_when_acceptable && acceptable(spec, current)); ++it) {
      // Forward differences of one step (backwards at the upper bound).
      Eigen::MatrixXd J(current.cells.size(), P);
      for (size_t k = 0; k < P; ++k) {
        std::vector<double> xk = x;
        const double h = x[k] + 1.0 <= hi[k] ? 1.0 : -1.0;
        xk[k] += h;
        const FitParameter& par = spec.parameters[k];
        const FitPoint moved = eval.at(values(xk), par.affects.empty() ? nullptr : &par.affects, &current);
        J.col(k) = (residuals(moved) - residuals(current)) / h;
        say(fmt::format("iteration {}: {} {} -> {}: cost {:.2f} m²", it + 1, par.key, valueText(values(x)[k]),
                        valueText(values(xk)[k]), moved.cost()));
      }
      report.sensitivity = J;
      report.linearised_at = values(x);
      bool moved = false;
      for (int attempt = 0; attempt < 3 && !moved; ++attempt) {
        Eigen::VectorXd step = levenbergMarquardtStep(J, residuals(current), lambda);
        // The response is far from linear (thresholds): at most two steps per parameter at once.
        const double longest = step.cwiseAbs().maxCoeff();
        if (longest > 2.0) step *= 2.0 / longest;
        std::vector<double> xt = x;
        for (size_t k = 0; k < P; ++k) xt[k] = std::clamp(x[k] + step[k], lo[k], hi[k]);
        const FitPoint trial = eval.at(values(xt));
        say(fmt::format("iteration {}: trial (lambda {:.3g}): {}", it + 1, lambda, describe(spec, trial)));
        if (trial.cost() < current.cost()) {
          x = xt;
          current = trial;
          report.accepted.push_back(trial);
          lambda /= 3;
          moved = true;
        } else {
          lambda *= 4;
        }
      }
      if (!moved) break;
    }
    report.best = current;
  } catch (const ScenarioCancelled&) {
    report.cancelled = true;
  }
  report.runs = eval.runs();
  report.within_tolerance = acceptable(spec, report.best);
  return report;
}

double CrossValidation::rms_m() const {
  double sum = 0;
  for (const HeldOutCell& h : cells) sum += h.cell.residual() * h.cell.residual();
  return cells.empty() ? 0.0 : std::sqrt(sum / cells.size());
}

CrossValidation crossValidate(const FitSpec& spec, const FitOptions& o) {
  CrossValidation cv;
  std::vector<std::string> names;
  for (const auto& [row, columns] : spec.batch.reference->cells) {
    for (const auto& [col, reference] : columns) names.push_back(row + " / " + col);
  }
  for (const std::string& name : names) {
    FitOptions fold = o;  // the same points/ folder: the folds share every point they meet
    fold.held_out = name;
    const auto say = o.log;
    fold.log = [&](const std::string& line) {
      if (say) say(fmt::format("[{} held out] {}", name, line));
    };
    const FitReport r = fit(spec, fold);
    cv.runs += r.runs;
    if (r.cancelled) {
      cv.cancelled = true;
      break;
    }
    for (const FitCell& cell : r.best.cells) {
      if (cell.held_out) cv.cells.push_back({cell, r.best});
    }
  }
  return cv;
}

std::string crossValidationMarkdown(const FitSpec& spec, const CrossValidation& cv, const FitPoint& all,
                                    double offset_steps) {
  std::string md = fmt::format("# Leave-one-out cross-validation of {}\n\n", spec.file);
  md += fmt::format(
      "Each cell held out in turn: the fit on the other cells from the file's start{} ({} iterations, not stopping at "
      "the tolerance), then the held-out cell as those parameters predict it. {} scenario runs.\n\n",
      offset_steps != 0 ? fmt::format(" moved {} steps (+, −, + ... by parameter)", offset_steps) : "", spec.iterations,
      cv.runs);
  md += "| cell | reference (m) | fitted on all (m) | its residual (m) | held out (m) | held-out residual (m) | the others' cost (m²) |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const HeldOutCell& h : cv.cells) {
    double fitted = 0;
    for (const FitCell& c : all.cells)
      if (c.row == h.cell.row && c.column == h.cell.column) fitted = c.simulated_m;
    md += fmt::format("| {} / {} | {:.2f} | {:.2f} | {:+.2f} | {:.2f} | {:+.2f} | {:.2f} |\n", h.cell.row, h.cell.column,
                      h.cell.reference_m, fitted, fitted - h.cell.reference_m, h.cell.simulated_m, h.cell.residual(),
                      h.fold.cost());
  }
  md += fmt::format("\nRMS of the held-out residuals: {:.2f} m over {} cells{}.\n", cv.rms_m(), cv.cells.size(),
                    cv.cancelled ? " (stopped early: not every cell was held out)" : "");
  md += "\nParameters of each fold:\n\n| held out |";
  for (const FitParameter& p : spec.parameters) md += fmt::format(" {} |", p.key);
  md += "\n|---|";
  for (size_t k = 0; k < spec.parameters.size(); ++k) md += "---|";
  md += "\n";
  for (const HeldOutCell& h : cv.cells) {
    md += fmt::format("| {} / {} |", h.cell.row, h.cell.column);
    for (double v : h.fold.values) md += fmt::format(" {} |", valueText(v));
    md += "\n";
  }
  return md;
}

std::vector<FitPoint> scan(const FitSpec& spec, size_t parameter, int steps, const FitOptions& o) {
  Evaluator eval(spec, o);
  const FitParameter& par = spec.parameters.at(parameter);
  std::vector<double> values;
  for (const FitParameter& p : spec.parameters) values.push_back(p.start);
  std::vector<FitPoint> points;
  const auto* affects = par.affects.empty() ? nullptr : &par.affects;
  for (int k = -steps; k <= steps; ++k) {
    const double v = toValue(par, k);
    if (v < par.min || v > par.max) continue;
    values[parameter] = v;
    points.push_back(eval.at(values, affects));
    if (o.log) o.log(fmt::format("scan {} = {}: {}", par.key, valueText(v), describe(spec, points.back())));
  }
  return points;
}

std::string scanMarkdown(const FitSpec& spec, size_t parameter, const std::vector<FitPoint>& points) {
  const FitParameter& par = spec.parameters.at(parameter);
  std::string md = fmt::format("# Scan of {} ({})\n\n| cell | reference (m) |", par.key, spec.file);
  for (const FitPoint& p : points) md += fmt::format(" {} |", valueText(p.values[parameter]));
  md += "\n|---|---|";
  for (size_t i = 0; i < points.size(); ++i) md += "---|";
  md += "\n";
  if (points.empty()) return md;
  for (size_t c = 0; c < points[0].cells.size(); ++c) {
    const FitCell& cell = points[0].cells[c];
    if (cell.runs == 0 && cell.failed == 0) continue;  // not seen by this parameter
    md += fmt::format("| {} / {} | {:.2f} |", cell.row, cell.column, cell.reference_m);
    for (const FitPoint& p : points) md += fmt::format(" {:.2f} |", p.cells[c].simulated_m);
    md += "\n";
  }
  return md;
}

std::string fitMarkdown(const FitSpec& spec, const FitReport& r) {
  std::string md = fmt::format("# Fit of {} to its reference\n\n", spec.batch.file);
  md += fmt::format("{} scenario runs. Best: cost {:.2f} m², worst cell {:.2f} m (tolerance {} m) — {}.\n\n",
                    r.runs, r.best.cost(), r.best.worst(), spec.tolerance_m,
                    r.within_tolerance ? "every cell within tolerance and in order" : "NOT within tolerance");
  md += "| parameter | start | best | min | max | step |\n|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < spec.parameters.size(); ++k) {
    const FitParameter& p = spec.parameters[k];
    md += fmt::format("| {} | {} | {} | {} | {} | {}{} |\n", p.key, valueText(p.start),
                      r.best.values.empty() ? "—" : valueText(r.best.values[k]), valueText(p.min), valueText(p.max),
                      p.log ? "×" : "±", valueText(p.step));
  }
  md += "\n| cell | reference (m) | start (m) | best (m) | spread (m) | residual (m) |\n|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < r.best.cells.size(); ++i) {
    const FitCell& c = r.best.cells[i];
    md += fmt::format("| {} / {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} | {:+.2f}{} |\n", c.row, c.column, c.reference_m,
                      r.start.cells.size() > i ? r.start.cells[i].simulated_m : 0.0, c.simulated_m, c.spread_m,
                      c.residual(), std::abs(c.residual()) > spec.tolerance_m ? " ✗" : "");
  }
  const std::vector<std::string> order = orderingViolations(r.best.cells, spec.ordering_margin_m);
  md += fmt::format("\nOrdering (references more than {} m apart keep their order): {}\n", spec.ordering_margin_m,
                    order.empty() ? "kept" : "");
  for (const std::string& v : order) md += "- " + v + "\n";
  if (r.sensitivity.size() > 0) {
    md += "\n## Sensitivity: change of each cell (m) for one step of each parameter\n\nAt ";
    for (size_t k = 0; k < spec.parameters.size(); ++k)
      md += fmt::format("{}{} = {}", k ? ", " : "", spec.parameters[k].key, valueText(r.linearised_at[k]));
    md += ".\n\n| cell |";
    for (const FitParameter& p : spec.parameters) md += fmt::format(" {} ({}{}) |", p.key, p.log ? "×" : "+", valueText(p.step));
    md += "\n|---|";
    for (size_t k = 0; k < spec.parameters.size(); ++k) md += "---|";
    md += "\n";
    for (Eigen::Index i = 0; i < r.sensitivity.rows(); ++i) {
      md += fmt::format("| {} / {} |", r.best.cells[i].row, r.best.cells[i].column);
      for (Eigen::Index k = 0; k < r.sensitivity.cols(); ++k) md += fmt::format(" {:+.2f} |", r.sensitivity(i, k));
      md += "\n";
    }
  }
  return md;
}

std::string fitOverridesYaml(const FitSpec& spec, const FitReport& r) {
  std::string y = fmt::format("# Best values of {} (cost {:.2f} m², worst cell {:.2f} m)\n", spec.file, r.best.cost(),
                              r.best.worst());
  for (size_t k = 0; k < spec.parameters.size() && k < r.best.values.size(); ++k)
    y += fmt::format("{}: {}\n", spec.parameters[k].key, valueText(r.best.values[k]));
  return y;
}

FitSpec loadFit(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadFitUnchecked(path); });
}

}  // namespace tunnelsim::sim
