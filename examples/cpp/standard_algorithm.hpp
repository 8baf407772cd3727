#pragma once
// The paper's standard algorithm, s = Σ θ·r, written against nothing but the readout's columns:
// what a team's own estimator looks like before it is put behind the pipe (standard_pipe.cpp)
// or the plug-in ABI (standard_plugin.cpp).

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace example {

struct StandardOptions {
  double range_scale = 1.07;       // the module's calibration: r = scale·raw + offset (cm)
  double range_offset_cm = -100;
  std::string axis = "norm";       // norm, x or y
  bool gyro_compensation = false;  // subtract the gyro integral from the flow integral

  static StandardOptions from(const std::map<std::string, std::string>& given) {
    StandardOptions o;
    for (const auto& [key, value] : given) {
      if (key == "range_scale") o.range_scale = std::stod(value);
      else if (key == "range_offset_cm") o.range_offset_cm = std::stod(value);
      else if (key == "axis") o.axis = value;
      else if (key == "gyro_compensation") o.gyro_compensation = value == "true";
      else throw std::invalid_argument("unknown option '" + key + "'");
    }
    if (o.axis != "norm" && o.axis != "x" && o.axis != "y") throw std::invalid_argument("axis: expected norm, x or y");
    return o;
  }
};

class Standard {
 public:
  explicit Standard(StandardOptions o) : o_(std::move(o)) {}

  /// One readout's flow integrals, gyro integrals and raw range; returns the distance so far.
  double update(double flow_x, double flow_y, double gyro_x, double gyro_y, int range_raw_cm) {
    if (o_.gyro_compensation) flow_x -= gyro_x, flow_y -= gyro_y;
    const double theta = o_.axis == "x" ? std::abs(flow_x) : o_.axis == "y" ? std::abs(flow_y)
                                                            : std::sqrt(flow_x * flow_x + flow_y * flow_y);
    // 0 is the Lidar Lite's "no return"; a raw value that calibrates to no range keeps the last.
    const double r = (o_.range_scale * range_raw_cm + o_.range_offset_cm) / 100.0;
    if (range_raw_cm > 0 && r > 0) range_m_ = r;
    distance_m_ += theta * range_m_;
    return distance_m_;
  }

 private:
  StandardOptions o_;
  double range_m_ = 0;
  double distance_m_ = 0;
};

}  // namespace example
