#pragma once
// A batch's results as tables: each cell the runs (seeds) of one row and column, with the
// reference beside it.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/experiments/batch_spec.hpp"

namespace tunnelsim::sim {

/// What an estimator reported in the runs that carry all of `labels` (axis name -> label;
/// "variant" -> variant name, "" for none): its `metric` (distance_m or error_m), a distance
/// scaled to the reference's ground truth when the batch has one.
struct CellValues {
  std::vector<double> values_m;
  int failed = 0;                    ///< matching runs that failed
  double mean() const;
  double spread() const;             ///< sample standard deviation (0 for fewer than two)
};
CellValues cellValues(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs,
                      const std::map<std::string, std::string>& labels, const std::string& estimator,
                      const std::string& metric = "distance_m");

/// table.md and table.csv: rows = table_rows × estimator, columns = table_columns; each cell the
/// mean distance over the other axes (seeds), its spread, and the reference with the error.
struct BatchTables {
  std::string markdown, csv;
};
BatchTables makeTables(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs);

}  // namespace tunnelsim::sim
