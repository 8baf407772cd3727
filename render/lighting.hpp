#pragma once
// The lights a frame is drawn under: the module's spots (LEDs), its laser pattern projector,
// and the ambient light. The tunnel's own lamps belong to the scene.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace tunnelsim::render {

/// The most spot lights a frame is drawn under (the shaders' arrays).
inline constexpr int kMaxSpots = 4;

/// A point light with a rotationally symmetric beam: I(θ) = intensity · cos^exponent θ.
/// exponent 1 is a bare Lambertian LED; larger values model a reflector or lens.
struct SpotLight {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();  ///< beam centre direction
  double intensity_w_sr = 1.0;                            ///< radiant intensity on the axis
  double cos_exponent = 1.0;
};

enum class PatternKind { DotGrid, Speckle, Lines };

/// A laser pattern projector (structured light): a projective light whose intensity over
/// direction is a pattern of Gaussian dots or lines.
struct Projector {
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();  ///< projects along +z
  PatternKind pattern = PatternKind::DotGrid;
  double pitch_rad = 0.01;      ///< angular spacing of dots or lines
  double sigma_rad = 0.001;     ///< angular 1σ radius of a dot or half-width of a line
  double half_fov_rad = 0.35;   ///< the pattern covers ±this about the axis (square)
  double power_w = 0.005;       ///< optical power in the pattern (camera-equivalent, see below)
  double zero_order_w = 0.0;    ///< power in the undiffracted spot on the axis (same units)
  /// Laser speckle, fixed to the surface: relative std of the light at a render sample, and
  /// the surface cell over which it decorrelates (0: none).
  double speckle_contrast = 0.0;
  double speckle_cell_m = 1e-3;
  /// Peak radiant intensity (W/sr) of one dot or line, from the power spread over the pattern.
  double peakIntensity() const;
  /// Peak radiant intensity (W/sr) of the zero-order spot (a dot of the pattern's σ).
  double zeroOrderPeakIntensity() const;
};

struct Lighting {
  double ambient_irradiance_w_m2 = 0.0;  ///< uniform, on every surface
  std::vector<SpotLight> spots;          ///< at most kMaxSpots
  std::optional<Projector> projector{};  ///< structured light, if on
};

}  // namespace tunnelsim::render
