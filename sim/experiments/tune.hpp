#pragma once
// Tuning an estimator on a batch's stored runs: nothing is rendered again, the search reads
// the logs the runs wrote (log.csv, truth.csv). A grid over the parameters, then Nelder–Mead
// (NLopt) on the continuous ones from the best grid point. Held-out scores come from k-fold
// over one of the batch's labels (a condition): tuned on the other folds, scored on this one.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "estimator/estimators.hpp"
#include "estimator/score.hpp"

namespace tunnelsim::sim {

/// One option of the estimator's section, searched.
struct TuneParameter {
  std::string key;               ///< key in the estimator's section, e.g. flow_noise_mps
  std::vector<std::string> grid; ///< the values the grid tries, as YAML scalars
  bool continuous = false;       ///< min and max given: Nelder–Mead refines it between them
  double min = 0, max = 0;
  bool log = false;              ///< grid and search in log(value)
};

enum class TuneStatistic { MeanAbs, MaxAbs, P90Abs };

/// A recorded flight to tune on (a tune file's `flights:`): its log, and what scores it.
struct TuneFlight {
  std::string log;               ///< the module's log.csv, a PX4 ULog or a DataFlash log
  std::string truth;             ///< a truth.csv ("": the log's own ground truth, or distance_m)
  double distance_m = 0;         ///< a length measured by hand (0: none)
  std::map<std::string, std::string> labels;  ///< its conditions, for the folds
  std::string where;             ///< "tune.yaml: flights[2]", for its errors
};

struct TuneSpec {
  std::string file;
  std::string runs_dir;          ///< a batch's output folder (runs.jsonl, runs/<id>/); or
  std::vector<TuneFlight> flights;  ///< recorded flights
  std::string estimator;         ///< whose options are searched: a name of estimatorNames()
  YAML::Node base;               ///< an `estimators:` block the search starts from (may be null)
  std::vector<TuneParameter> parameters;
  std::string value = "error_pct";  ///< what a run scores: error_pct, error_m or rmse_m
  TuneStatistic statistic = TuneStatistic::MeanAbs;  ///< how the runs' values become one
  std::string fold_by;           ///< the label whose values are the folds ("": the first with two or more)
  int evaluations = 200;         ///< Nelder–Mead evaluations per search
};

/// Reads a tune file; throws ConfigError with every problem found.
TuneSpec loadTune(const std::string& path);

/// A finished run of a batch, as the tuner needs it.
struct StoredRun {
  std::string id;
  std::map<std::string, std::string> labels;
  estimator::SensorLog log;
  std::vector<estimator::SensorLog> extra_logs;  ///< its extra sensors' logs (log_<name>.csv), in name order
  estimator::ReferenceTrack truth;
};

/// Every run of a batch folder that finished, with its log and truth (in id order).
std::vector<StoredRun> loadStoredRuns(const std::string& dir);
/// What a tune file tunes on: its batch folder's runs, or its flights, each log read by content
/// and scored by its truth file, its own ground truth, or a distance measured by hand (a line
/// from 0 at the first readout to it at the last). Throws LogError naming the flight.
std::vector<StoredRun> loadTuneRuns(const TuneSpec& spec);

struct TuneSetting {
  std::vector<std::string> values;  ///< one per parameter, in the file's order (YAML scalars)
  double objective = 0;            ///< the statistic over the runs it was scored on
};

struct TuneFold {
  std::string label;               ///< the held-out value of fold_by
  size_t train_runs = 0, test_runs = 0;
  TuneSetting best;                ///< tuned on the other folds
  double held_out = 0;             ///< that setting's statistic on this fold
  double base_held_out = 0;        ///< the starting setting's statistic on this fold
};

struct TuneReport {
  std::string fold_by;
  TuneSetting base;                ///< the starting options, on every run
  TuneSetting best;                ///< tuned on every run
  std::vector<TuneSetting> evaluated;  ///< every setting the all-run search scored, in order
  std::vector<TuneFold> folds;
  /// The statistic over every run, each scored by the setting tuned without its fold.
  double held_out = 0;
  std::map<std::string, double> base_value, best_value, held_out_value;  ///< per run id
  size_t estimator_runs = 0;       ///< estimator passes over one log, in all searches
  double seconds = 0;
};

struct TuneOptions {
  std::function<void(const std::string&)> log;  ///< progress lines
};

TuneReport tune(const TuneSpec& spec, const std::vector<StoredRun>& runs, const TuneOptions& options = {});

/// Whether `name` is one of the user's estimators (estimators.external) in `options`.
bool isExternal(const estimator::EstimatorsOptions& options, const std::string& name);
/// The node of an `estimators:` block that holds the options of the estimator `name`: a
/// built-in's own section, an external one's `options` (a new node is made where written).
YAML::Node estimatorSection(YAML::Node estimators, const std::string& name, bool external);
/// The estimators' options with the base block and then `values` applied; throws ConfigError.
estimator::EstimatorsOptions tunedOptions(const TuneSpec& spec, const std::vector<std::string>& values);
/// One run's value (spec.value) for the estimator under `options`.
double runValue(const TuneSpec& spec, const estimator::EstimatorsOptions& options, const StoredRun& run);
/// The statistic of a set of run values.
double statistic(TuneStatistic s, std::vector<double> values);

/// tune.md: the search, the best setting, held-out scores per fold and per condition.
std::string tuneMarkdown(const TuneSpec& spec, const TuneReport& report, const std::vector<StoredRun>& runs);
/// best.yaml: a drop-in `estimators:` block with the tuned values.
std::string bestYaml(const TuneSpec& spec, const TuneReport& report);
/// evaluations.csv: each setting of the all-run search and its objective.
std::string evaluationsCsv(const TuneSpec& spec, const TuneReport& report);

}  // namespace tunnelsim::sim
