#include "render/fog.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::render {

double henyeyGreenstein(double cos_theta, double g) {
  const double q = 1.0 + g * g - 2.0 * g * cos_theta;
  return (1.0 - g * g) / (4.0 * M_PI * q * std::sqrt(q));
}

double backscatterVeil(const FogOptions& fog, const Lighting& lighting, const Eigen::Isometry3d& T_world_camera,
                       double range_m) {
  const double sigma = fog.extinction_per_m;
  if (sigma <= 0 || !(range_m > 0)) return 0.0;
  const Eigen::Vector3d camera = T_world_camera.translation(), axis = T_world_camera.linear().col(2);
  // The integrand peaks within a few LED offsets of the lens and is smooth beyond: steps
  // spaced evenly in log s from 1 mm, midpoint rule.
  constexpr int kSteps = 256;
  const double s0 = std::min(1e-3, 0.5 * range_m), ratio = std::log(range_m / s0);
  double veil = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double a = s0 * std::exp(ratio * i / kSteps), b = s0 * std::exp(ratio * (i + 1) / kSteps);
    const double s = 0.5 * (a + b);
    const Eigen::Vector3d x = camera + s * axis;
    double in_scattered = 0;
    for (const SpotLight& spot : lighting.spots) {
      const Eigen::Vector3d to_x = x - spot.p_world;
      const double d = to_x.norm();
      const Eigen::Vector3d l = to_x / d;
      const double beam = std::pow(std::max(l.dot(spot.axis_world.normalized()), 0.0), spot.cos_exponent);
      const double irradiance = spot.intensity_w_sr * beam / (d * d) * std::exp(-sigma * d);
      in_scattered += irradiance * henyeyGreenstein(l.dot(-axis), fog.asymmetry);
    }
    veil += fog.scattering_albedo * sigma * in_scattered * std::exp(-sigma * s) * (b - a);
  }
  return veil;
}

}  // namespace tunnelsim::render
