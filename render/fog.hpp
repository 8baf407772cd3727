#pragma once
// What fog does that a surface shader cannot: the module's own lights scattered back into the
// camera by the air between it and the surface, a veil over the whole (narrow) view.

#include <Eigen/Geometry>

#include "render/lighting.hpp"
#include "render/scene.hpp"

namespace tunnelsim::render {

/// Henyey–Greenstein phase function (per steradian) at the scattering angle's cosine.
double henyeyGreenstein(double cos_theta, double g);

/// Radiance (W·m⁻²·sr⁻¹) of the light the spots scatter towards the camera along its optical
/// axis, over `range_m` of fog: ∫ σ_s·p(θ)·E(s)·e^(−σs) ds, E the spot's irradiance at the
/// path's point after e^(−σ·d) of its own way there. Zero in clear air.
double backscatterVeil(const FogOptions& fog, const Lighting& lighting, const Eigen::Isometry3d& T_world_camera,
                       double range_m);

}  // namespace tunnelsim::render
