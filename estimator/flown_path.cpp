#include "estimator/flown_path.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "estimator/log_fields.hpp"

namespace tunnelsim::estimator {

using log_fields::head;
using log_fields::instance;
using log_fields::microseconds;

namespace {

/// A topic of the path, the estimator's own first, else the simulator's ground truth.
const ULogTopic* pathTopic(const ULogFile& file, const std::string& name) {
  const ULogTopic* t = file.topic(name);
  return t && !t->samples.empty() ? t : file.topic(name + "_groundtruth");
}

FlownPath loggedPath(const ULogFile& file) {
  const ULogTopic* position = pathTopic(file, "vehicle_local_position");
  const ULogTopic* attitude = pathTopic(file, "vehicle_attitude");
  if (!position || !attitude) {
    throw LogError(fmt::format("{}: no path: a ULog needs vehicle_local_position and vehicle_attitude (or their _groundtruth)", file.source));
  }
  FlownPath path;
  const PackedField pt = position->field("timestamp"), x = position->field("x"), y = position->field("y"), z = position->field("z");
  for (size_t k = 0; k < position->samples.size(); ++k) {
    path.positions.push_back({microseconds(position->value(k, pt), "vehicle_local_position's timestamp"), position->value(k, x),
                              position->value(k, y), position->value(k, z)});
  }
  const PackedField at = attitude->field("timestamp");
  const PackedField q[4] = {attitude->field("q[0]"), attitude->field("q[1]"), attitude->field("q[2]"), attitude->field("q[3]")};
  for (size_t k = 0; k < attitude->samples.size(); ++k) {
    TimedAttitude a;
    a.t_us = microseconds(attitude->value(k, at), "vehicle_attitude's timestamp");
    for (int i = 0; i < 4; ++i) a.q[i] = attitude->value(k, q[i]);
    path.attitudes.push_back(a);
  }
  return path;
}

/// Roll, pitch, yaw (rad, the aerospace sequence z-y-x) as the quaternion body -> local.
TimedAttitude fromEuler(int64_t t_us, double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2), cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {t_us, {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy}};
}

FlownPath loggedPath(const DataFlashFile& file) {
  const DataFlashMessages* ekf = file.find("XKF1");
  const DataFlashMessages* att = file.find("ATT");
  if (!ekf || !att) throw LogError(fmt::format("{}: no path: a DataFlash log needs XKF1 and ATT", file.source));
  FlownPath path;
  const PackedField et = ekf->field("TimeUS"), n = ekf->field("PN"), e = ekf->field("PE"), d = ekf->field("PD");
  for (const size_t k : instance(*ekf, 0, "C")) {
    path.positions.push_back({microseconds(ekf->value(k, et), "XKF1's TimeUS"), ekf->value(k, n), ekf->value(k, e), ekf->value(k, d)});
  }
  const PackedField t = att->field("TimeUS"), roll = att->field("Roll"), pitch = att->field("Pitch"), yaw = att->field("Yaw");
  constexpr double kRad = M_PI / 180;  // ATT logs degrees
  for (size_t k = 0; k < att->payloads.size(); ++k) {
    path.attitudes.push_back(fromEuler(microseconds(att->value(k, t), "ATT's TimeUS"), att->value(k, roll) * kRad,
                                       att->value(k, pitch) * kRad, att->value(k, yaw) * kRad));
  }
  return path;
}

/// A path's samples must be finite and in time order, at least two of each.
void checkPath(const FlownPath& path, const std::string& source) {
  const auto check = [&](const auto& samples, const char* what, auto finite) {
    if (samples.size() < 2) throw LogError(fmt::format("{}: the path has {} {} sample(s); it needs two", source, samples.size(), what));
    for (size_t k = 0; k < samples.size(); ++k) {
      if (!finite(samples[k])) throw LogError(fmt::format("{}: {} sample {} is not a number", source, what, k + 1));
      if (k > 0 && samples[k].t_us <= samples[k - 1].t_us) {
        throw LogError(fmt::format("{}: {} sample {}: timestamp {} is not after the previous {}", source, what, k + 1,
                                   samples[k].t_us, samples[k - 1].t_us));
      }
    }
  };
  check(path.positions, "position", [](const TimedPosition& p) { return std::isfinite(p.x + p.y + p.z); });
  check(path.attitudes, "attitude", [](const TimedAttitude& a) {
    const double norm = a.q[0] * a.q[0] + a.q[1] * a.q[1] + a.q[2] * a.q[2] + a.q[3] * a.q[3];
    return std::isfinite(norm) && norm > 0.5 && norm < 2;
  });
}

}  // namespace

FlownPath flownPath(const ULogFile& file) {
  FlownPath path = loggedPath(file);
  checkPath(path, file.source);
  return path;
}

FlownPath flownPath(const DataFlashFile& file) {
  FlownPath path = loggedPath(file);
  checkPath(path, file.source);
  return path;
}

FlownPath readFlownPathFile(const std::string& path) {
  if (!std::ifstream(path)) throw LogError(fmt::format("{}: cannot read", path));
  const std::string start = head(path);
  if (isULog(start)) return flownPath(readULogFile(path));
  if (isDataFlash(start)) return flownPath(readDataFlashFile(path));
  throw LogError(fmt::format("{}: not a PX4 ULog or an ArduPilot DataFlash log", path));
}

}  // namespace tunnelsim::estimator
