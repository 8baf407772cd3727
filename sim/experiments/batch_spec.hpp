#pragma once
// A batch file: a base scenario crossed with a matrix of overrides (and named variants), each
// run of it with a stable id, and the scenario each run loads.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/config/scenario_config.hpp"

namespace tunnelsim::sim {

/// One axis of the matrix: a config key path and its values, each with a label.
struct BatchAxis {
  std::string name;                  ///< label of the axis (defaults to the key path)
  /// Dotted key paths into the scenario, e.g. trajectory.facing; with several, each value is a
  /// list of one value per key (conditions that set more than one key, not a full product).
  std::vector<std::string> keys;
  std::vector<std::string> labels;   ///< one per value, for ids and tables
  std::vector<YAML::Node> values;
};

/// A named set of overrides crossed with the matrix.
struct BatchVariant {
  std::string name;
  std::vector<std::pair<std::string, YAML::Node>> overrides;
};

/// Where a reference table (field measurements) sits and which estimator it is compared with.
struct BatchReference {
  std::string file;                  ///< YAML: cells: {row label: {column label: value}}
  std::string estimator = "standard";
  /// The distance the field runs covered; when set, simulated distances are compared as
  /// distance × ground_truth_m / the run's own truth, so shorter runs can stand in.
  double ground_truth_m = 0;
  std::map<std::string, std::map<std::string, double>> cells;
};

struct BatchSpec {
  std::string file;                  ///< the batch file
  std::string base_file;             ///< the base scenario
  YAML::Node base;                   ///< its YAML
  std::vector<BatchAxis> axes;
  std::vector<BatchVariant> variants;  ///< empty: one unnamed variant
  std::string table_rows, table_columns;  ///< axis names laid out in the table
  /// What a table cell shows of each run: the estimator's distance_m, or its error_m against
  /// the run's own truth (for batches whose rows change the module, not the walk).
  std::string table_value = "distance_m";
  std::optional<BatchReference> reference;
  /// report: {algorithm: [axes]}: a recommendation report (report.md) whose algorithms are
  /// each estimator under each label of these axes (e.g. gyro compensation), and whose
  /// conditions are the other axes' labels but the seed.
  std::optional<std::vector<std::string>> report_algorithm_axes;
};

/// One run of the batch: its overrides in matrix order and a stable id.
struct BatchRun {
  size_t index = 0;                  ///< position in matrix order
  std::string id;                    ///< readable and stable: labels joined, plus a hash
  std::map<std::string, std::string> labels;  ///< axis name (and "variant") -> label
  std::vector<std::pair<std::string, YAML::Node>> overrides;
};

/// A scalar as written, anything else as flow-style YAML (for ids, records and groups).
std::string yamlText(const YAML::Node& node);

/// The matrix axis of that name, or null.
const BatchAxis* findAxis(const BatchSpec& spec, const std::string& name);

/// Reads a batch file; throws ConfigError with every problem found.
BatchSpec loadBatch(const std::string& path);
/// Expands the matrix (axes in order, the last varying fastest; variants outermost).
std::vector<BatchRun> expandBatch(const BatchSpec& spec);
/// The scenario YAML of one run: the base with the run's overrides applied.
std::string runScenarioText(const BatchSpec& spec, const BatchRun& run);
/// That scenario loaded, its errors naming the run; throws ConfigError.
ScenarioConfig loadRunConfig(const BatchSpec& spec, const BatchRun& run);

}  // namespace tunnelsim::sim
