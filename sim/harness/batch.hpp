#pragma once
// Scenario batches: a base scenario crossed with a matrix of overrides, run on all cores,
// recorded run by run in runs.jsonl, resumable, shardable, and summarised in tables.

#include <yaml-cpp/yaml.h>

#include <atomic>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tunnelsim::sim {

struct ScenarioConfig;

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

/// Where a batch stands: runs, and camera frames over all workers (the total is the runs'
/// nominal frame counts, corrected to the real count as each run ends).
struct BatchProgress {
  size_t runs_done = 0, runs_total = 0, failed = 0;
  int64_t frames_done = 0, frames_total = 0;
};

/// How jobs > 1 run side by side.
enum class BatchWorkers {
  Processes,  ///< forked worker processes (default: llvmpipe renders one context at a time per
              ///< process); threads instead when this process has used GL already
  Threads,    ///< threads of this process, one GL context each
};

struct BatchOptions {
  std::string out_dir;
  int jobs = 1;                      ///< workers
  BatchWorkers workers = BatchWorkers::Processes;  ///< what a worker is, when jobs > 1
  bool resume = false;               ///< skip runs already in runs.jsonl
  int shard = 0, shards = 1;         ///< run only indices ≡ shard (mod shards)
  bool write_runs = true;            ///< per-run folders (log.csv, ..., frame.png)
  const std::atomic<bool>* cancel = nullptr;  ///< set to stop early (runs under way are dropped)
  /// Called every progress_interval_s while runs go on, and once at the end; from the calling thread.
  std::function<void(const BatchProgress&)> progress;
  double progress_interval_s = 0.5;
};

struct BatchSummary {
  size_t total = 0, done = 0, failed = 0, skipped = 0;
  bool cancelled = false;
};

/// Runs the batch, appending to out_dir/runs.jsonl, then rewrites it in matrix order.
BatchSummary runBatch(const BatchSpec& spec, const BatchOptions& options);

/// The runs.jsonl records of a folder, by id (a torn last line is ignored).
std::map<std::string, nlohmann::json> readRuns(const std::string& dir);
/// Writes records in matrix order (by "index"), atomically.
void writeRuns(const std::string& dir, const std::map<std::string, nlohmann::json>& runs);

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
