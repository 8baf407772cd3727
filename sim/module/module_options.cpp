#include "sim/module/module_options.hpp"

namespace tunnelsim::sim {

Eigen::Isometry3d sensorMount(Facing module, const ExtraSensorOptions& sensor) {
  // Each camera at rest looks at its surface with x along the tunnel: the mount turns the
  // module's camera into the sensor's.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Trajectory::restRotation(module).transpose() * Trajectory::restRotation(sensor.facing);
  T.translation() = sensor.offset_m;
  return T;
}

}  // namespace tunnelsim::sim
