#pragma once
// A run's files: log.csv (what the module's logger writes), truth.csv, estimates.csv, result.json.

#include <nlohmann/json.hpp>
#include <string>

#include "sim/harness/scenario.hpp"

namespace tunnelsim::sim {

/// The result.json document (deterministic: no wall times in it).
nlohmann::json resultJson(const ScenarioConfig& config, const RunResult& result);

void writeTruthCsv(std::ostream& out, const std::vector<TruthSample>& truth);
/// Each estimator's distance at each readout, beside the truth (for plots).
void writeEstimatesCsv(std::ostream& out, const RunResult& result);

/// Writes the four files into `dir` (created if needed). Each file is written under a
/// temporary name and renamed, and result.json comes last, so a directory with a result.json
/// holds a complete run.
void writeRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result);

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace tunnelsim::sim
