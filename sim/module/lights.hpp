#pragma once
// The module's own lights: two LEDs beside the lens and a laser with a diffractive element,
// each with its options, and what they put on the surface at a camera pose (spots, and a
// projector whose power is what reaches the sensor of the laser's light, with its speckle).

#include <Eigen/Geometry>
#include <utility>
#include <vector>

#include "render/lighting.hpp"
#include "sim/module/camera_sensor.hpp"

namespace tunnelsim::sim {

/// The module's LEDs (Cree XHP-50), aimed along the optical axis.
struct LedOptions {
  bool enabled = true;                 ///< switched on (unless module.lighting says otherwise)
  double flux_lm = 1000.0;             ///< luminous flux of each LED (XHP-50: ~2250 lm at 19 W)
  double efficacy_lm_per_w = 300.0;    ///< lumens per radiant watt of a white LED's spectrum
  double cos_exponent = 1.0;           ///< beam I(θ) ∝ cos^n θ: 1 = bare die (120°), more = optic
  std::vector<Eigen::Vector3d> offsets_m{{0.0, 0.04, 0.0}, {0.0, -0.04, 0.0}};  ///< from the lens, camera frame
  /// On-axis radiant intensity of one LED: Φ = 2π·I₀/(n+1) for a cos^n beam.
  double intensity_w_sr() const;
};

/// A visible laser with a diffractive element, on the module: it moves with the camera.
struct StructuredLightOptions {
  bool enabled = false;                        ///< switched on (unless module.lighting says otherwise)
  render::PatternKind pattern = render::PatternKind::DotGrid;  ///< dot_grid, speckle or lines
  double power_mw = 5.0;                       ///< the laser diode's optical power (class 3R: ≤ 5 mW)
  double wavelength_nm = 650.0;                ///< red laser diode
  double doe_efficiency = 0.75;                ///< share of the power the diffractive element puts in the pattern
  double zero_order_fraction = 0.01;           ///< share left undiffracted, in one spot on the axis
  double filter_transmission = 0.5;            ///< the lens's IR-block filter at the laser's wavelength
  double quantum_efficiency = 0.35;            ///< MT9V034 at the laser's wavelength
  bool laser_speckle = true;                   ///< coherent light's grain, fixed to the surface
  double pitch_deg = 0.5;                      ///< angular spacing of dots or lines
  double spot_deg = 0.05;                      ///< 1σ angular size of a dot or line (divergence)
  double fov_deg = 40.0;                       ///< full angle the pattern covers
  Eigen::Vector3d offset_m{0.06, 0.0, 0.0};    ///< from the lens, camera frame
  double tilt_deg = 0.0;                       ///< turned about camera y, towards -x for > 0
  double roll_deg = 0.0;                       ///< the pattern turned about its own axis against the sensor's rows
};

/// Which of the module's lights are on. `custom` leaves it to each light's `enabled`.
enum class LightingPreset { Custom, NoLeds, Leds, StructuredLight, LedsAndStructuredLight };

/// The module's lights that are on, after the lighting preset.
struct ModuleLights {
  bool leds = false, structured_light = false;
};
ModuleLights lightsOn(LightingPreset preset, const LedOptions& leds, const StructuredLightOptions& laser);

/// What reaches the sensor of a laser watt, as a share of a watt of the camera's own
/// effective wavelength (filter, QE and photons per joule at each wavelength).
double cameraEquivalentLaserShare(const StructuredLightOptions& laser, const CameraOptions& camera);

/// Laser speckle at the render samples, as the renderer draws it: (contrast, surface cell),
/// from λ, F#, the binned pixel and the surface `standoff_m` away.
std::pair<double, double> laserSpeckle(const StructuredLightOptions& laser, const CameraOptions& camera,
                                       double standoff_m);

/// The module's lights, worked out once for a run, placed at each camera pose.
class ModuleLighting {
 public:
  /// `standoff_m` sizes the speckle's cells; `ambient_irradiance_w_m2` is the scene's.
  ModuleLighting(LightingPreset preset, const LedOptions& leds, const StructuredLightOptions& laser,
                 const CameraOptions& camera, double standoff_m, double ambient_irradiance_w_m2);

  ModuleLights on() const { return on_; }
  /// The lights at the camera pose, into `into` (its storage kept: no allocation per frame).
  void at(const Eigen::Isometry3d& T_world_camera, render::Lighting& into) const;
  render::Lighting at(const Eigen::Isometry3d& T_world_camera) const;

 private:
  void placeProjector(const Eigen::Isometry3d& T_world_camera, render::Lighting& into) const;

  LedOptions leds_;
  StructuredLightOptions laser_;
  ModuleLights on_;
  double ambient_w_m2_;
  double laser_share_;                  ///< cameraEquivalentLaserShare()
  std::pair<double, double> speckle_;   ///< laserSpeckle(), when the laser is on and speckles
};

}  // namespace tunnelsim::sim
