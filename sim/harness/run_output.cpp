#include "sim/harness/run_output.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tunnelsim::sim {

namespace fs = std::filesystem;

nlohmann::json resultJson(const ScenarioConfig& config, const RunResult& result) {
  nlohmann::json j;
  j["truth_distance_m"] = result.truth_distance_m;
  for (const auto& [name, s] : result.scores) {
    j["estimators"][name] = {{"distance_m", s.distance_m},
                             {"error_m", s.error_m},
                             {"error_pct", s.error_pct},
                             {"rmse_m", s.rmse_m}};
  }
  j["flow"] = {{"method", config.module.flow.method == FlowMethodKind::Klt ? "klt" : "px4flow"},
               {"mean_quality", result.flow.mean_quality},
               {"valid_readout_fraction", result.flow.valid_readout_fraction},
               {"valid_frame_fraction", result.flow.valid_frame_fraction}};
  j["seed"] = config.seed;
  j["readouts"] = result.log.size();
  j["frames"] = result.times.frames;
  return j;
}

void writeTruthCsv(std::ostream& out, const std::vector<TruthSample>& truth) {
  out << "t_us,x_m,y_m,z_m,distance_m,speed_mps,range_m\n";
  for (const TruthSample& s : truth) {
    out << fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", s.t_us, s.p_world.x(),
                       s.p_world.y(), s.p_world.z(), s.distance_m, s.speed_mps, s.range_m);
  }
}

void writeEstimatesCsv(std::ostream& out, const RunResult& result) {
  out << "t_us,truth_m";
  for (const auto& [name, track] : result.tracks) out << "," << name << "_m";
  out << "\n";
  for (size_t i = 0; i < result.truth.size(); ++i) {
    out << fmt::format("{},{:.6f}", result.truth[i].t_us, result.truth[i].distance_m);
    for (const auto& [name, track] : result.tracks) out << fmt::format(",{:.6f}", track.distance_m.at(i));
    out << "\n";
  }
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", temporary));
    out << content;
    if (!out.flush()) throw std::runtime_error(fmt::format("{}: write failed", temporary));
  }
  fs::rename(temporary, path);
}

void writeRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result) {
  fs::create_directories(dir);
  const fs::path base(dir);
  fs::remove(base / "result.json");  // a stale result must not vouch for new files
  std::ostringstream log, truth, estimates;
  estimator::writeLog(log, result.log);
  writeTruthCsv(truth, result.truth);
  writeEstimatesCsv(estimates, result);
  writeFileAtomic((base / "log.csv").string(), log.str());
  writeFileAtomic((base / "truth.csv").string(), truth.str());
  writeFileAtomic((base / "estimates.csv").string(), estimates.str());
  writeFileAtomic((base / "result.json").string(), resultJson(config, result).dump(2) + "\n");
}

}  // namespace tunnelsim::sim
