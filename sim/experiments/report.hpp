#pragma once
// The recommendation report of a batch: for each condition (the labels of every axis but the
// seed and the algorithm's), each algorithm's error over the seeds, ranked, with the physical
// reason that dominates it, read from the runs' own diagnostics; then what the batch says,
// factor by factor, about what to take underground.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"

namespace tunnelsim::sim {

/// What one run's diagnostics say of the mechanisms that decide its error.
struct RunDiagnostics {
  double valid_frame_fraction = 0, mean_quality = 0, rotation_share = 0, lidar_no_return = 0;
  double surface_speed_mps = 0, mean_speed_mps = 0;
  double module_power_w = 0, module_mass_g = 0;  ///< what the module's parts cost (result.json's module)
};
RunDiagnostics diagnosticsOf(const nlohmann::json& result);
/// Each diagnostic's mean over the runs.
RunDiagnostics meanDiagnostics(const std::vector<RunDiagnostics>& runs);

/// The mechanism with the largest share of error it can cause, in words with its number.
std::string dominantReason(const RunDiagnostics& d);

struct Report {
  std::string markdown, csv;
};
/// Empty unless the batch asks for a report (spec.report_algorithm_axes).
Report makeReport(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs);

}  // namespace tunnelsim::sim
