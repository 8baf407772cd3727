#pragma once
// The design search: which module and algorithm to take, over the conditions a batch names and
// the unknowns nobody has measured. Every discrete choice is crossed; the continuous ranges of
// each combination are searched by NLopt; short runs screen every design, full runs confirm the
// best few, and the report says how well the screen ranked them.

#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/experiments/batch_spec.hpp"
#include "sim/experiments/report.hpp"

namespace tunnelsim::sim {

/// A discrete choice: each option a named set of overrides.
struct DesignChoice {
  std::string name;
  std::vector<std::string> options;
  std::vector<std::vector<std::pair<std::string, YAML::Node>>> overrides;  ///< one set per option
};

/// A continuous scenario key searched within its bounds.
struct DesignRange {
  std::string key;
  double min = 0, max = 0;
};

/// A scene or module key whose true value is not known: a range sampled, or a list of values.
struct DesignUnknown {
  std::string key;
  double min = 0, max = 0;      ///< a range, when `values` is empty
  std::vector<double> values;   ///< a list
};

struct DesignSpec {
  std::string file;
  BatchSpec conditions;                   ///< the batch whose matrix gives the conditions and seeds
  std::vector<DesignChoice> choices;
  std::vector<DesignRange> ranges;
  std::vector<DesignUnknown> unknowns;
  int unknown_samples = 1;                ///< points of the unknowns' space each design is flown in
  uint64_t unknown_seed = 1;              ///< their space-filling sequence's shift
  double max_power_w = 0, max_mass_g = 0; ///< constraints (0: none)
  int constraints_line = 0;               ///< where the file sets them
  double percentile = 90;                 ///< the objective: this percentile of |error %|
  std::vector<std::string> estimators;    ///< the algorithms a design may take (empty: every one)
  double screen_distance_m = 4, confirm_distance_m = 12;
  int confirm_best = 3;                   ///< designs confirmed at full length
  int max_evaluations = 8;                ///< NLopt's budget per combination of choices (with ranges)
  bool sensitivity = true;                ///< fly the recommendation at each unknown's ends
  bool band_check = true;                 ///< and on samples and seeds the search did not use
  /// How far off the simulation itself can be, in % of the distance: the calibration's held-out
  /// RMS (docs/calibration.md), carried into the recommendation's band.
  double calibration_error_pct = 0;
};

/// What a seed axis's values are shifted by for the band's check on seeds the search did not use.
constexpr uint64_t kHeldOutSeedShift = 1000;

/// Reads a design file; throws ConfigError with every problem found, and when no combination of
/// its choices, at the centre or any corner of its ranges, keeps to its budget.
DesignSpec loadDesign(const std::string& path);

/// The first `n` points (from the origin) of a d-dimensional Halton sequence in [0, 1)^d, shifted (modulo 1) by a
/// random vector drawn from `seed`: space-filling, and the same for the same seed.
std::vector<std::vector<double>> haltonPoints(size_t n, size_t d, uint64_t seed);

/// One design: an option of each choice and a value of each range.
struct Design {
  std::vector<int> option;        ///< per choice
  std::vector<double> values;     ///< per range
};

/// One condition of the batch (its labels but the seed), over the unknowns' samples and seeds:
/// the design's algorithm's percentile and worst, and the mechanism its runs' diagnostics name.
struct DesignCondition {
  std::string name;
  double objective_pct = 0, worst_pct = 0;
  RunDiagnostics mean;
  size_t runs = 0;
};

/// A design flown over every condition × unknown sample × seed at one length.
struct DesignScore {
  bool feasible = true;
  double power_w = 0, mass_g = 0;
  std::string estimator;          ///< the design's algorithm: the best of those allowed
  double objective_pct = 0;       ///< its percentile of |error %|
  double worst_pct = 0;           ///< its largest |error %|
  /// The same percentile within each sample of the unknowns, and within each seed: their
  /// least and largest (how much of the answer the unknowns and the seeds move).
  double unknowns_low_pct = 0, unknowns_high_pct = 0, seeds_low_pct = 0, seeds_high_pct = 0;
  std::vector<double> sample_pct;         ///< the percentile within each sample of the unknowns, in order
  std::vector<DesignCondition> conditions;
  size_t runs = 0, failed = 0;
};

/// What one unknown does to the recommendation: its p at the unknown's two ends, the other
/// unknowns at the middle of theirs. The largest swing is the measurement worth taking first.
struct UnknownSwing {
  std::string key;
  double low = 0, high = 0;          ///< the unknown's values
  double low_pct = 0, high_pct = 0;  ///< the recommendation's percentile at each
  double swing() const { return std::abs(high_pct - low_pct); }
};

struct DesignResult {
  Design design;
  std::string label;              ///< the choices' option names and the ranges' values
  DesignScore screen;
  bool confirmed = false;
  DesignScore confirm;
};

struct DesignReport {
  std::vector<DesignResult> results;  ///< every design screened, in search order
  double rank_correlation = 0;       ///< Spearman's ρ of screen against confirm, over the confirmed
  size_t runs = 0;                   ///< runs this search flew (not found done)
  size_t flights = 0;                ///< runs its evaluations hold, flown now or before
  bool cancelled = false;
  bool sharded = false;              ///< a shard's screening only: nothing confirmed
  int best = -1;                     ///< the recommended design: the confirmed feasible one of least objective
  std::vector<UnknownSwing> sensitivity;  ///< per unknown, largest swing first (spec.sensitivity)
  /// The recommendation at full length on the next samples of the unknowns' sequence and on
  /// seeds shifted by kHeldOutSeedShift (spec.band_check): does its band hold?
  bool band_checked = false;
  DesignScore held_out;
};

struct DesignOptions {
  std::string out_dir;                ///< evaluations/<hash>/ per design and length (resumable)
  int jobs = 1;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const std::string&)> log;
  /// Screen only the combinations of choices ≡ shard (mod shards), and confirm nothing: a
  /// shard's evaluations, imported into one folder (importEvaluations), make the whole search's.
  int shard = 0, shards = 1;
};

DesignReport searchDesigns(const DesignSpec& spec, const DesignOptions& options);

/// Copies every evaluation of each `from` folder (a shard's --out) into `out_dir`'s evaluations/,
/// skipping those it has; returns how many it copied. Each lands whole (copied aside, renamed).
size_t importEvaluations(const std::vector<std::string>& from, const std::string& out_dir);

/// The scenario the recommended design flies at full length, in the batch's first condition and
/// the middle of the unknowns (for its contact sheet).
ScenarioConfig recommendedConfig(const DesignSpec& spec, const DesignReport& report);

/// The designs not dominated in (objective, power, mass) among the feasible screened ones.
std::vector<int> paretoFront(const DesignReport& report);
/// design.md: every design's cost and score, the Pareto front, the recommendation.
std::string designMarkdown(const DesignSpec& spec, const DesignReport& report);
/// best.yaml: the recommended design's overrides and algorithm, as key paths.
std::string designBestYaml(const DesignSpec& spec, const DesignReport& report);
/// designs.csv: one row per design.
std::string designCsv(const DesignSpec& spec, const DesignReport& report);

}  // namespace tunnelsim::sim
