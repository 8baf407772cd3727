#include "sim/run/run_output.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "estimator/px4_ulog.hpp"
#include "sim/world/recorded_trajectory.hpp"

#include "sim/module/lens.hpp"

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
  j["flow"] = {{"method", flowMethodName(config.module.flow.method)},
               {"mean_quality", result.flow.mean_quality},
               {"valid_readout_fraction", result.flow.valid_readout_fraction},
               {"valid_frame_fraction", result.flow.valid_frame_fraction},
               {"rotation_share", result.flow.rotation_share}};
  for (const SensorResult& s : result.extra_sensors) {
    const ExtraSensorOptions& o = config.module.extra_sensors.at(s.name);
    j["extra_sensors"][s.name] = {{"method", flowMethodName(o.flow.method)},
                                  {"mean_quality", s.flow.mean_quality},
                                  {"valid_readout_fraction", s.flow.valid_readout_fraction},
                                  {"valid_frame_fraction", s.flow.valid_frame_fraction},
                                  {"rotation_share", s.flow.rotation_share}};
  }
  j["lidar"] = {{"pulses", result.lidar.pulses},
                {"no_return_fraction", result.lidar.no_return_fraction},
                {"mean_excess_m", result.lidar.mean_excess_m}};
  j["view"] = {{"mean_speed_mps", result.mean_speed_mps}, {"surface_speed_mps", result.surface_speed_mps}};
  const CameraOptions camera = flowCamera(config.module);
  const ThinLens lens = ThinLens::of(camera);
  const double binned_pixel_m = camera.pixel_pitch_um * 1e-6 * camera.binning;
  j["camera"] = {{"field_of_view_deg", fieldOfView_deg(camera.window_px * camera.pixel_pitch_um * 1e-6, lens.focal_length_m)},
                 {"focus_m", camera.focus_m}};
  if (camera.focus_m > 0) {  // where the blur circle stays under a binned pixel (none: all in focus)
    const double far = lens.farLimit_m(binned_pixel_m);
    j["camera"]["depth_of_field_m"] = {lens.nearLimit_m(binned_pixel_m), std::isinf(far) ? nlohmann::json() : nlohmann::json(far)};
  }
  const ModuleCost cost = moduleCost(config.module);
  j["module"] = {{"power_w", cost.power_w}, {"mass_g", cost.mass_g}, {"parts", nlohmann::json::array()}};
  for (const PartLine& part : cost.parts) {
    j["module"]["parts"].push_back(
        {{"part", part.part}, {"count", part.count}, {"power_w", part.power_w}, {"mass_g", part.mass_g}});
  }
  j["seed"] = config.seed;
  j["readouts"] = result.log.size();
  j["frames"] = result.times.frames;
  return j;
}

std::string extraSensorLogName(const std::string& sensor) { return "log_" + sensor + ".csv"; }

std::vector<std::string> extraSensorLogs(const std::string& dir) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 8 && name.rfind("log_", 0) == 0 && name.substr(name.size() - 4) == ".csv") {
      paths.push_back(e.path().string());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

void writeTruthCsv(std::ostream& out, const std::vector<TruthSample>& truth) {
  out << "t_us,x_m,y_m,z_m,distance_m,speed_mps,range_m\n";
  for (const TruthSample& s : truth) {
    out << fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", s.t_us, s.p_world.x(),
                       s.p_world.y(), s.p_world.z(), s.distance_m, s.speed_mps, s.range_m);
  }
}

void writeEstimatesCsv(std::ostream& out, const RunResult& result) {
  // An external estimator's speed and variance, where it gives them, follow its distance.
  out << "t_us,truth_m";
  for (const auto& [name, track] : result.tracks) {
    out << "," << name << "_m";
    if (!track.speed_mps.empty()) out << "," << name << "_speed_mps";
    if (!track.variance_m2.empty()) out << "," << name << "_variance_m2";
  }
  out << "\n";
  for (size_t i = 0; i < result.truth.size(); ++i) {
    out << fmt::format("{},{:.6f}", result.truth[i].t_us, result.truth[i].distance_m);
    for (const auto& [name, track] : result.tracks) {
      out << fmt::format(",{:.6f}", track.distance_m.at(i));
      if (!track.speed_mps.empty()) out << fmt::format(",{:.6f}", track.speed_mps.at(i));
      if (!track.variance_m2.empty()) out << fmt::format(",{:.6g}", track.variance_m2.at(i));
    }
    out << "\n";
  }
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  const char* data = content.data();
  size_t left = content.size();
  int error = 0;
  while (left > 0 && !error) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error = errno;
    else data += n, left -= size_t(n);
  }
  if (::close(fd) != 0 && !error) error = errno;  // a full disk may show only at close
  if (!error && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error) {
    ::unlink(temporary.c_str());
    throw OutputError(fmt::format("{}: cannot write: {}", path, std::strerror(error)));
  }
}

void writeImageAtomic(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> png;
  cv::imencode(".png", image, png);
  writeFileAtomic(path, std::string(png.begin(), png.end()));
}

void createFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
}

void writeFlightULog(std::ostream& out, const ScenarioConfig& config, const RunResult& result,
                     const std::vector<PoseSample>& poses) {
  estimator::FlownPath truth;
  for (const PoseSample& p : poses) {
    const auto [position, attitude] = asLogged(p.t_us, p.T_world_camera, config.trajectory.facing);
    truth.positions.push_back(position);
    truth.attitudes.push_back(attitude);
  }
  estimator::writePx4ULog(out, result.log, config.estimators.standard, truth, "TunnelSim");
}

void writeRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     const RunExtras& extras) {
  createFolder(dir);
  const fs::path base(dir);
  std::error_code ec;
  fs::remove(base / "result.json", ec);  // a stale result must not vouch for new files
  if (ec) throw OutputError(fmt::format("{}: cannot remove: {}", (base / "result.json").string(), ec.message()));
  std::ostringstream log, truth, estimates;
  estimator::writeLog(log, result.log);
  writeTruthCsv(truth, result.truth);
  writeEstimatesCsv(estimates, result);
  writeFileAtomic((base / "log.csv").string(), log.str());
  for (const SensorResult& s : result.extra_sensors) {
    std::ostringstream extra;
    estimator::writeLog(extra, s.log);
    writeFileAtomic((base / extraSensorLogName(s.name)).string(), extra.str());
  }
  writeFileAtomic((base / "truth.csv").string(), truth.str());
  writeFileAtomic((base / "estimates.csv").string(), estimates.str());
  if (!extras.frame.empty()) writeImageAtomic((base / "frame.png").string(), extras.frame);
  if (!extras.ulog_truth.empty()) {
    std::ostringstream ulog;
    writeFlightULog(ulog, config, result, extras.ulog_truth);
    writeFileAtomic((base / "flight.ulg").string(), ulog.str());
  }
  writeFileAtomic((base / "result.json").string(), resultJson(config, result).dump(2) + "\n");
}

}  // namespace tunnelsim::sim
