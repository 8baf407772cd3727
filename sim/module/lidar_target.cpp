#include "sim/module/lidar_target.hpp"

#include <cmath>
#include <limits>

#include "render/noise.hpp"
#include "render/water.hpp"

namespace tunnelsim::sim {

double rangeAlong(const render::Scene& scene, const Eigen::Isometry3d& T, const Eigen::Vector3d& offset) {
  const auto hit = scene.raycast(T * offset, T.linear().col(2));
  return hit ? hit->distance_m : std::numeric_limits<double>::infinity();
}

LidarTargeting::LidarTargeting(const render::Scene& scene) : scene_(scene) {
  for (const render::Material& m : scene_.materials()) {
    foam_levels_.push_back(render::patchThreshold(m.foam_fraction, render::kFoamLayer));
  }
}

bool LidarTargeting::onFoam(int material, const Eigen::Vector2d& surface_m, double y_m, double t_s) const {
  const render::Material& m = scene_.materials()[material];
  if (m.foam_fraction <= 0) return false;
  // The foam drifts with the surface, in the renderer's phases: foam where they blend to more
  // than half of it.
  double foam = 0;
  for (const render::FlowPhase& p : render::flowPhases(m, t_s)) {
    const Eigen::Vector2d at = render::carriedCoordinate(m, p, surface_m, y_m, t_s);
    foam += p.weight * (render::patchField(at.x(), at.y(), m.foam_scale_m, render::kFoamLayer) > foam_levels_[material]);
  }
  return foam > 0.5;
}

namespace {
double lidarReflectance(const render::Material& m) { return m.lidar_reflectance >= 0 ? m.lidar_reflectance : m.albedo; }
}  // namespace

LidarTarget LidarTargeting::at(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset, double t_s) const {
  const Eigen::Vector3d from = T * offset, axis = T.linear().col(2);
  const auto hit = scene_.raycast(from, axis);
  if (!hit) return {};
  const render::Material& m = scene_.materials()[hit->material];
  const double cos_i = std::abs(hit->normal_world.dot(axis));
  const Eigen::Vector3d at = from + hit->distance_m * axis;
  if (onFoam(hit->material, hit->surface_m, at.y(), t_s)) return {hit->distance_m, cos_i, m.foam_lidar_reflectance, 0.0};
  LidarTarget target{hit->distance_m, cos_i, lidarReflectance(m), m.specular, m.roughness};
  if (m.refractive_index <= 0) return target;
  // Into the water by Snell's law, on to the invert under it, and back.
  const double eta = 1.0 / m.refractive_index, sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return target;  // reflected whole (only from a surface less dense than air)
  const Eigen::Vector3d& n = hit->normal_world;  // faces the lidar
  const Eigen::Vector3d into = (eta * axis + (eta * cos_i - std::sqrt(1.0 - sin2_t)) * n).normalized();
  const auto bottom = scene_.raycastSubmerged(at, into);
  if (!bottom) return target;
  const double path = bottom->distance_m;
  target.beneath = {LidarLite::twoWayTransmission(cos_i, m.refractive_index, path, m.attenuation_per_m),
                    hit->distance_m + path / m.refractive_index,  // the invert seen through the water
                    hit->distance_m + m.refractive_index * path,  // light is n times slower there
                    std::abs(bottom->normal_world.dot(into)),
                    lidarReflectance(scene_.materials()[bottom->material])};
  return target;
}

}  // namespace tunnelsim::sim
