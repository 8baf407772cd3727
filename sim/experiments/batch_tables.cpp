#include "sim/experiments/batch_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

namespace tunnelsim::sim {

double CellValues::mean() const {
  double sum = 0;
  for (double v : values_m) sum += v;
  return values_m.empty() ? 0.0 : sum / values_m.size();
}

double CellValues::spread() const {
  if (values_m.size() < 2) return 0.0;
  const double m = mean();
  double ss = 0;
  for (double v : values_m) ss += (v - m) * (v - m);
  return std::sqrt(ss / (values_m.size() - 1));
}

CellValues cellValues(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs,
                      const std::map<std::string, std::string>& labels, const std::string& estimator,
                      const std::string& metric) {
  CellValues out;
  const double ground_truth = spec.reference && metric == "distance_m" ? spec.reference->ground_truth_m : 0.0;
  for (const auto& [id, j] : runs) {
    const auto run_labels = j.value("labels", nlohmann::json::object());
    const bool matches = std::all_of(labels.begin(), labels.end(), [&](const auto& kv) {
      return run_labels.value(kv.first, std::string()) == kv.second;
    });
    if (!matches) continue;
    if (j.value("status", "") != "ok") {
      ++out.failed;
      continue;
    }
    const nlohmann::json& result = j["result"];
    double d = result["estimators"][estimator][metric].get<double>();
    if (ground_truth > 0) d *= ground_truth / result["truth_distance_m"].get<double>();
    out.values_m.push_back(d);
  }
  return out;
}

BatchTables makeTables(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs) {
  const BatchAxis* rows = findAxis(spec, spec.table_rows);
  const BatchAxis* cols = findAxis(spec, spec.table_columns);
  BatchTables t;
  if (!rows || !cols) return t;
  // Estimators seen in the results, in name order.
  std::set<std::string> estimators;
  for (const auto& [id, j] : runs)
    if (j.contains("result")) for (const auto& [name, v] : j["result"]["estimators"].items()) estimators.insert(name);
  std::vector<std::string> variants;
  for (const BatchVariant& v : spec.variants) variants.push_back(v.name);

  t.markdown = fmt::format("| {} | estimator |", rows->name);
  for (const std::string& c : cols->labels) t.markdown += fmt::format(" {} |", c);
  t.markdown += "\n|---|---|";
  for (size_t i = 0; i < cols->labels.size(); ++i) t.markdown += "---|";
  t.markdown += "\n";
  t.csv = "variant,row,estimator,column,mean_m,spread_m,runs,failed,reference_m,error_m,value\n";
  for (const std::string& variant : variants) {
    for (const std::string& row : rows->labels) {
      for (const std::string& est : estimators) {
        const std::string row_name = variant.empty() ? row : variant + " / " + row;
        t.markdown += fmt::format("| {} | {} |", row_name, est);
        for (const std::string& col : cols->labels) {
          const CellValues cell_values =
              cellValues(spec, runs, {{rows->name, row}, {cols->name, col}, {"variant", variant}}, est,
                         spec.table_value);
          const std::vector<double>& values = cell_values.values_m;
          const int failed = cell_values.failed;
          const double mean = cell_values.mean(), spread = cell_values.spread();
          std::optional<double> ref;
          if (spec.reference && spec.reference->estimator == est && spec.reference->cells.count(row) &&
              spec.reference->cells.at(row).count(col)) {
            ref = spec.reference->cells.at(row).at(col);
          }
          std::string cell = values.empty() ? "—" : fmt::format("{:.2f}", mean);
          if (values.size() > 1) cell += fmt::format(" ± {:.2f}", spread);
          if (ref && !values.empty()) cell += fmt::format(" (field {:.2f}, {:+.2f})", *ref, mean - *ref);
          if (failed) cell += fmt::format(" [{} failed]", failed);
          t.markdown += " " + cell + " |";
          t.csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", variant, row, est, col,
                               values.empty() ? "" : fmt::format("{:.4f}", mean),
                               values.empty() ? "" : fmt::format("{:.4f}", spread), values.size(), failed,
                               ref ? fmt::format("{:.4f}", *ref) : "",
                               ref && !values.empty() ? fmt::format("{:.4f}", mean - *ref) : "", spec.table_value);
        }
        t.markdown += "\n";
      }
    }
  }
  t.markdown += spec.table_value == "error_m" ? "\nError in metres (the estimate − the run's own truth)" : "\nDistance in metres";
  t.markdown += ": the mean over a cell's runs, ± their sample standard deviation where "
                "there are several (seeds), and the field value with the difference where the batch has a reference.\n";
  if (spec.reference && spec.reference->ground_truth_m > 0) {
    t.markdown += fmt::format("Each run's distance is scaled to the reference's {} m (× {} m / the run's own truth).\n",
                              spec.reference->ground_truth_m, spec.reference->ground_truth_m);
  }
  return t;
}

}  // namespace tunnelsim::sim
