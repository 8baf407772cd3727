#include "sim/module/lights.hpp"

#include <algorithm>
#include <cmath>

#include "render/noise.hpp"

namespace tunnelsim::sim {

double LedOptions::intensity_w_sr() const {
  return flux_lm / efficacy_lm_per_w * (cos_exponent + 1) / (2 * M_PI);
}

ModuleLights lightsOn(LightingPreset preset, const LedOptions& leds, const StructuredLightOptions& laser) {
  switch (preset) {
    case LightingPreset::Custom: return {leds.enabled, laser.enabled};
    case LightingPreset::NoLeds: return {false, false};
    case LightingPreset::Leds: return {true, false};
    case LightingPreset::StructuredLight: return {false, true};
    case LightingPreset::LedsAndStructuredLight: return {true, true};
  }
  return {false, false};
}

double cameraEquivalentLaserShare(const StructuredLightOptions& sl, const CameraOptions& c) {
  // The camera model counts every watt as light of its effective wavelength through its lens
  // transmission and QE; a laser watt carries λ_laser/λ_camera as many photons, and passes the
  // IR-block filter and the silicon at the laser's own wavelength.
  return sl.filter_transmission / c.lens_transmission * sl.quantum_efficiency / c.quantum_efficiency *
         sl.wavelength_nm / c.wavelength_nm;
}

std::pair<double, double> laserSpeckle(const StructuredLightOptions& sl, const CameraOptions& c, double standoff_m) {
  // Subjective speckle through the lens's pupil: grains 2.44·λ·F# across (the Airy disc),
  // whose intensity is correlated over A_c = λ²z²/A_pupil = (4/π)(λ·F#)² (Goodman, Speckle
  // Phenomena in Optics, §4.6: the correlation area of a circular pupil). A binned pixel of
  // area p² sums N = p²/A_c independent cells, so its contrast is 1/√N (at most 1).
  const double lambda_f_m = sl.wavelength_nm * 1e-9 * c.f_number;
  const double correlation_area_m2 = 4.0 / M_PI * lambda_f_m * lambda_f_m;
  const double binned_m = c.pixel_pitch_um * 1e-6 * c.binning;
  const double binned_contrast = std::min(1.0, std::sqrt(correlation_area_m2) / binned_m);
  // Rendered as a one-octave field fixed to the surface, one cell per render sample at the
  // nominal standoff, with the amplitude that leaves `binned_contrast` after binning.
  const int k = c.render_samples_per_binned_px;
  const double sample_on_surface_m = binned_m / k * standoff_m / (c.focal_length_mm * 1e-3);
  const double amplitude = binned_contrast / render::binnedNoiseStdRatio(k, render::kSpeckleLayer);
  return {amplitude, sample_on_surface_m};
}

ModuleLighting::ModuleLighting(LightingPreset preset, const LedOptions& leds, const StructuredLightOptions& laser,
                               const CameraOptions& camera, double standoff_m, double ambient_irradiance_w_m2)
    : leds_(leds), laser_(laser), on_(lightsOn(preset, leds, laser)), ambient_w_m2_(ambient_irradiance_w_m2),
      laser_share_(cameraEquivalentLaserShare(laser, camera)) {
  // Its statistics cost a few million noise samples: only for runs whose laser is on.
  if (laser.laser_speckle && on_.structured_light) speckle_ = laserSpeckle(laser, camera, standoff_m);
}

render::Lighting ModuleLighting::at(const Eigen::Isometry3d& T_world_camera) const {
  render::Lighting light;
  at(T_world_camera, light);
  return light;
}

void ModuleLighting::at(const Eigen::Isometry3d& T_world_camera, render::Lighting& light) const {
  light.spots.clear();  // keeps its capacity: no allocation from frame to frame
  light.projector.reset();
  light.ambient_irradiance_w_m2 = ambient_w_m2_;
  if (on_.leds) {
    for (const Eigen::Vector3d& offset : leds_.offsets_m) {
      render::SpotLight spot;
      spot.p_world = T_world_camera * offset;
      spot.axis_world = T_world_camera.linear().col(2);
      spot.intensity_w_sr = leds_.intensity_w_sr();
      spot.cos_exponent = leds_.cos_exponent;
      light.spots.push_back(spot);
    }
  }
  if (on_.structured_light) placeProjector(T_world_camera, light);
}

void ModuleLighting::placeProjector(const Eigen::Isometry3d& T_world_camera, render::Lighting& light) const {
  const StructuredLightOptions& sl = laser_;
  const double deg = M_PI / 180;
  render::Projector p;
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
  T_camera_projector.translation() = sl.offset_m;
  T_camera_projector.linear() = (Eigen::AngleAxisd(-sl.tilt_deg * deg, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(sl.roll_deg * deg, Eigen::Vector3d::UnitZ()))
                                    .toRotationMatrix();
  p.T_world_projector = T_world_camera * T_camera_projector;
  p.pattern = sl.pattern;
  p.pitch_rad = sl.pitch_deg * deg;
  p.sigma_rad = sl.spot_deg * deg;
  p.half_fov_rad = 0.5 * sl.fov_deg * deg;
  p.power_w = sl.power_mw * 1e-3 * sl.doe_efficiency * laser_share_;
  p.zero_order_w = sl.power_mw * 1e-3 * sl.zero_order_fraction * laser_share_;
  if (sl.laser_speckle) std::tie(p.speckle_contrast, p.speckle_cell_m) = speckle_;
  light.projector = p;
}

}  // namespace tunnelsim::sim
