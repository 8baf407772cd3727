#pragma once
// Fitting a batch's physical parameters to its reference table (a field result):
// Levenberg–Marquardt on the cells' residuals, with a finite-difference Jacobian that doubles
// as the report of how sensitive each cell is to each parameter.

#include <Eigen/Core>

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"

namespace tunnelsim::sim {

/// A scenario key searched by the fit.
struct FitParameter {
  std::string key;            ///< dotted scenario key path, e.g. scene.lamps.intensity_w_sr
  double start = 0, min = 0, max = 0;
  double step = 0;            ///< one unit of the search: a factor when `log`, else an amount
  bool log = false;           ///< search in log(value): for positive, scale-like quantities
  /// Axis name -> the labels of the only runs that can see this parameter (e.g. a floor
  /// material is not in view when the camera faces the ceiling). Empty: every run.
  std::map<std::string, std::vector<std::string>> affects;
};

struct FitSpec {
  std::string file;
  BatchSpec batch;            ///< the batch, with the fit's overrides and axis restrictions applied
  std::vector<FitParameter> parameters;
  double tolerance_m = 2.5;   ///< every cell's |simulated − reference| must be at most this
  double ordering_margin_m = 1.0;  ///< cells whose references differ by more must keep their order
  int iterations = 3;         ///< Jacobian evaluations at most
};

/// Reads a fit file; throws ConfigError with every problem found.
FitSpec loadFit(const std::string& path);

/// One table cell: the reference and the simulation's mean (and spread) over its runs.
struct FitCell {
  std::string row, column;
  double reference_m = 0, simulated_m = 0, spread_m = 0;
  size_t runs = 0;
  int failed = 0;
  bool held_out = false;  ///< simulated, but left out of the fit's objective (cross-validation)
  double residual() const { return simulated_m - reference_m; }
};

struct FitPoint {
  std::vector<double> values;  ///< one per parameter, in the file's order
  std::vector<FitCell> cells;  ///< the reference's cells, in table order
  double cost() const;         ///< sum of squared residuals (m²), held-out cells left out
  double worst() const;        ///< largest |residual| (m), held-out cells left out
};

/// Pairs of cells on one row whose references differ by more than the margin and whose
/// simulated values are in the other order, as "row: a < b" texts (held-out cells left out).
std::vector<std::string> orderingViolations(const std::vector<FitCell>& cells, double margin_m);

struct FitReport {
  FitPoint start, best;
  std::vector<FitPoint> accepted;  ///< the points the search moved to, in order
  /// cells × parameters: change of each cell (m) for one step of each parameter, at the last
  /// point the search linearised (`linearised_at`).
  Eigen::MatrixXd sensitivity;
  std::vector<double> linearised_at;
  size_t runs = 0;                 ///< scenario runs made (runs found done are not counted)
  bool within_tolerance = false;   ///< best: every cell within tolerance and in order
  bool cancelled = false;
};

struct FitOptions {
  std::string out_dir;             ///< points/<hash>/runs.jsonl per evaluated point (resumable)
  int jobs = 1;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const std::string&)> log;  ///< progress lines
  /// A cell ("row / column") the objective leaves out. The search then runs all its iterations
  /// on the other cells instead of stopping once they are within tolerance.
  std::string held_out;
  /// Start this many steps away from the file's start: + for the first parameter, − for the
  /// second and so on (within the bounds), to see whether a fit comes back to where it was.
  double start_offset_steps = 0;
};

/// Searches the parameters from their start values; stops after `iterations` linearisations or
/// once every cell is within tolerance and in order.
FitReport fit(const FitSpec& spec, const FitOptions& options);

/// Leave-one-out: for each reference cell, the fit on the others from the file's start, and
/// that cell as the refitted parameters predict it.
struct HeldOutCell {
  FitCell cell;                 ///< at the fold's best point: its residual is the held-out error
  FitPoint fold;                ///< the fold's best point (the other cells' fit)
  bool cancelled = false;
};
struct CrossValidation {
  std::vector<HeldOutCell> cells;
  size_t runs = 0;
  bool cancelled = false;
  double rms_m() const;         ///< of the held-out residuals
};
CrossValidation crossValidate(const FitSpec& spec, const FitOptions& options);
/// cross_validation.md: each cell's held-out residual beside its fitted one, and their RMS.
/// `all_cells`: the fit on every cell from the same start; `offset_steps` as FitOptions says.
std::string crossValidationMarkdown(const FitSpec& spec, const CrossValidation& cv, const FitPoint& all_cells,
                                    double offset_steps = 0);

/// One parameter swept over start·step^k (log) or start + k·step, k = -steps..steps within its
/// bounds, the others at their start: where a cell responds at all (thresholds make many
/// cells flat over most of a range, where a Jacobian sees nothing).
std::vector<FitPoint> scan(const FitSpec& spec, size_t parameter, int steps, const FitOptions& options);
std::string scanMarkdown(const FitSpec& spec, size_t parameter, const std::vector<FitPoint>& points);

/// fit.md: parameters, cells with residuals, ordering, sensitivities.
std::string fitMarkdown(const FitSpec& spec, const FitReport& report);
/// The best values as scenario key paths, for pasting into the scene and configs.
std::string fitOverridesYaml(const FitSpec& spec, const FitReport& report);

/// The search's own arithmetic, exposed for tests: one damped Gauss–Newton step in the
/// parameters' step units, for residuals r and Jacobian J (cells × parameters).
Eigen::VectorXd levenbergMarquardtStep(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, double lambda);

}  // namespace tunnelsim::sim
