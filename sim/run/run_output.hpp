#pragma once
// A run's files: log.csv (what the module's logger writes; log_<name>.csv for each extra
// sensor), truth.csv, estimates.csv, result.json; flight.ulg, the module's log as PX4 logs a
// flow sensor, when asked for.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "sim/run/scenario.hpp"

namespace tunnelsim::sim {

/// The result.json document (deterministic: no wall times in it).
nlohmann::json resultJson(const ScenarioConfig& config, const RunResult& result);

/// An extra sensor's log file in a run folder: log_<name>.csv.
std::string extraSensorLogName(const std::string& sensor);
/// The extra sensors' logs a run folder holds, in name order (the order the run fused them in).
std::vector<std::string> extraSensorLogs(const std::string& dir);

void writeTruthCsv(std::ostream& out, const std::vector<TruthSample>& truth);
/// Each estimator's distance at each readout, beside the truth (for plots).
void writeEstimatesCsv(std::ostream& out, const RunResult& result);

/// The run's log, calibrated range and ground truth as a PX4 ULog (estimator::writePx4ULog),
/// the truth turned from the world frame (x along the tunnel, z up) into PX4's north-east-down.
void writeFlightULog(std::ostream& out, const ScenarioConfig& config, const RunResult& result,
                     const std::vector<PoseSample>& truth);

/// What a run folder holds besides the four files.
struct RunExtras {
  cv::Mat frame;       ///< frame.png, when not empty
  std::vector<PoseSample> ulog_truth;  ///< flight.ulg, with this ground truth, when not empty (Scenario::poses)
};

/// Writes the four files and the extras into `dir` (created if needed). Each file is written
/// under a temporary name and renamed, and result.json comes last, so a directory with a
/// result.json holds a complete run. Throws OutputError.
void writeRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     const RunExtras& extras = {});

/// An output file that could not be written (a full disk, a read-only folder): the message
/// names the file and the system's reason. Nothing already written under its name is touched.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename); on
/// failure removes the temporary and throws OutputError.
void writeFileAtomic(const std::string& path, const std::string& content);
/// The same for an image, PNG-encoded.
void writeImageAtomic(const std::string& path, const cv::Mat& image);
/// Creates a folder and its parents; OutputError when it cannot.
void createFolder(const std::string& dir);

}  // namespace tunnelsim::sim
