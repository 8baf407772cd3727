#pragma once
// What the lidar's pulse meets along its axis in a scene: the surface, foam floating on it, or
// through water the invert under it (sim/module/lidar.hpp turns that into a reading).

#include <Eigen/Geometry>
#include <vector>

#include "render/scene.hpp"
#include "sim/module/lidar.hpp"

namespace tunnelsim::sim {

/// Distance from `T * offset` along the camera's optical axis to the first surface (infinite
/// when none).
double rangeAlong(const render::Scene& scene, const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& offset);

class LidarTargeting {
 public:
  /// The scene must outlive it.
  explicit LidarTargeting(const render::Scene& scene);
  /// The target of a pulse fired from `offset` (camera frame) along the optical axis at t.
  LidarTarget at(const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& offset, double t_s) const;

 private:
  /// Whether foam covers the point `surface_m` (lateral position y) of material m at t (the
  /// renderer's foam field).
  bool onFoam(int material, const Eigen::Vector2d& surface_m, double y_m, double t_s) const;

  const render::Scene& scene_;
  std::vector<double> foam_levels_;  ///< per material: its foam field's threshold
};

}  // namespace tunnelsim::sim
