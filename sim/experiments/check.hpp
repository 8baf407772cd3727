#pragma once
// Check suites: a batch plus bounds on its results, for CI ("floor + LEDs: prediction within
// 3 %"), with a JUnit XML report.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"

namespace tunnelsim::sim {

struct CheckSpec {
  std::string name;
  std::map<std::string, std::string> where;  ///< axis name -> label the runs must have
  std::string estimator = "standard";
  std::string metric = "abs_error_pct";      ///< see checkMetrics()
  std::optional<double> min, max;
  /// reference_error_m only: one outcome per table cell (mean over the cell's runs, seeds).
  bool per_cell = false;
  double ordering_margin_m = 1.0;            ///< reference_order: references further apart keep their order
};

struct CheckSuite {
  std::string file;
  BatchSpec batch;
  std::vector<CheckSpec> checks;
};

struct CheckOutcome {
  std::string name;
  bool passed = false;
  double value = 0;   ///< mean of the metric over the matching runs
  size_t runs = 0;
  std::string message;
};

/// Metric names: abs_error_pct, error_pct, error_m, distance_m, rmse_m (of the estimator),
/// mean_quality, valid_readout_fraction (of the flow), and against the batch's reference table:
/// reference_error_m (cell mean − field value, distances scaled to the field's ground truth) and
/// reference_order (the number of cell pairs on a row out of the field's order).
const std::vector<std::string>& checkMetrics();

CheckSuite loadCheckSuite(const std::string& path);
std::vector<CheckOutcome> evaluateChecks(const CheckSuite& suite, const std::map<std::string, nlohmann::json>& runs);
std::string junitXml(const CheckSuite& suite, const std::vector<CheckOutcome>& outcomes);

}  // namespace tunnelsim::sim
