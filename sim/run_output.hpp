#pragma once
// A run's files: log.csv (what the module's logger writes), truth.csv, result.json.

#include <nlohmann/json.hpp>
#include <string>

#include "sim/scenario.hpp"

namespace tunnelsim::sim {

/// The result.json document (deterministic: no wall times in it).
nlohmann::json resultJson(const ScenarioConfig& config, const RunResult& result);

void writeTruthCsv(std::ostream& out, const std::vector<TruthSample>& truth);

/// Writes the three files into `dir` (created if needed). Each file is written under a
/// temporary name and renamed, and result.json comes last, so a directory with a result.json
/// holds a complete run.
void writeRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result);

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace tunnelsim::sim
