#include "sim/config/scenario_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <tuple>
#include <fstream>
#include <sstream>

namespace tunnelsim::sim {

namespace fs = std::filesystem;

// ---- estimator options -------------------------------------------------------------------

namespace {
const std::vector<std::pair<std::string, estimator::FlowAxis>> kAxes = {
    {"norm", estimator::FlowAxis::Norm}, {"x", estimator::FlowAxis::X}, {"y", estimator::FlowAxis::Y}};
}

}  // namespace tunnelsim::sim

namespace tunnelsim::estimator {
void bind(sim::Binder& b, MeasurementOptions& o) {
  b.choice("axis", o.axis, sim::kAxes);
  b.field("range_scale", o.range_scale, sim::Bounds::positive());
  b.field("range_offset_cm", o.range_offset_cm);
  b.field("gyro_compensation", o.gyro_compensation);
}

void bind(sim::Binder& b, PredictionOptions& o) {
  bind(b, o.measurement);
  b.field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.field("history", o.history, sim::Bounds::between(1, kMaxPredictionHistory));
  b.choice("combine", o.combine,
           {{"mean", PredictionCombine::Mean},
            {"median", PredictionCombine::Median},
            {"least_squares", PredictionCombine::LeastSquares}});
  b.field("clamp_negative", o.clamp_negative);
  b.choice("velocity", o.velocity,
           {{"read_interval", PredictionVelocity::ReadInterval},
            {"integration_timespan", PredictionVelocity::IntegrationTimespan}});
}

void bind(sim::Binder& b, HoldLastOptions& o) {
  bind(b, o.measurement);
  b.field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
}

void bind(sim::Binder& b, ImuPredictionOptions& o) {
  bind(b, o.measurement);
  b.field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.field("bias_time_s", o.bias_time_s, sim::Bounds::between(0.01, 1e6));
  b.field("clamp_negative", o.clamp_negative);
}

void bind(sim::Binder& b, KalmanOptions& o) {
  bind(b, o.measurement);
  b.field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.field("flow_noise_mps", o.flow_noise_mps, sim::Bounds::between(1e-6, 1e3));
  b.field("range_noise_m", o.range_noise_m, sim::Bounds::between(0, 10));
  b.field("accel_noise_mps2_rt_hz", o.accel_noise_mps2_rt_hz, sim::Bounds::between(1e-6, 1e3));
  b.field("motion_noise_mps2_rt_hz", o.motion_noise_mps2_rt_hz, sim::Bounds::between(1e-6, 1e3));
  b.field("bias_walk_mps2_rt_s", o.bias_walk_mps2_rt_s, sim::Bounds::between(0, 1e3));
  b.field("initial_speed_sigma_mps", o.initial_speed_sigma_mps, sim::Bounds::between(0, 1e3));
  b.field("initial_bias_sigma_mps2", o.initial_bias_sigma_mps2, sim::Bounds::between(0, 1e3));
  b.field("gate_sigma", o.gate_sigma, sim::Bounds::between(0.1, 1e3));
  b.field("max_rejections", o.max_rejections, sim::Bounds::between(1, 100000));
  b.field("clamp_negative", o.clamp_negative);
}
}  // namespace tunnelsim::estimator

// ---- scene options -----------------------------------------------------------------------

namespace tunnelsim::render {
void bind(sim::Binder& b, Material& m) {
  b.field("albedo", m.albedo, sim::Bounds::between(0, 1));
  b.field("contrast", m.contrast, sim::Bounds::between(0, 5));
  b.field("grain_m", m.grain_m, sim::Bounds::positive());
  b.field("octaves", m.octaves, sim::Bounds::between(1, 16));
  b.field("relief_m", m.relief_m, sim::Bounds::atLeast(0));
  b.field("relief_scale_m", m.relief_scale_m, sim::Bounds::positive());
  b.field("specular", m.specular, sim::Bounds::between(0, 1));
  b.field("roughness", m.roughness, sim::Bounds::between(0.01, 1));
  b.field("tile_size_m", m.tile_size_m, sim::Bounds::atLeast(0));
  b.field("grout_width_m", m.grout_width_m, sim::Bounds::atLeast(0));
  b.field("grout_albedo", m.grout_albedo, sim::Bounds::between(0, 1));
  b.field("seam_pitch_m", m.seam_pitch_m, sim::Bounds::atLeast(0));
  b.field("seam_pitch_around_m", m.seam_pitch_around_m, sim::Bounds::atLeast(0));
  b.field("seam_width_m", m.seam_width_m, sim::Bounds::positive());
  b.field("seam_height_m", m.seam_height_m, sim::Bounds::atLeast(0));
  b.field("seam_albedo", m.seam_albedo, sim::Bounds::between(0, 1));
  b.field("wet_fraction", m.wet_fraction, sim::Bounds::between(0, 1));
  b.field("wet_scale_m", m.wet_scale_m, sim::Bounds::positive());
  b.field("wet_darkening", m.wet_darkening, sim::Bounds::between(0, 1));
  b.field("worn_fraction", m.worn_fraction, sim::Bounds::between(0, 1));
  b.field("worn_scale_m", m.worn_scale_m, sim::Bounds::positive());
  b.field("worn_texture", m.worn_texture, sim::Bounds::between(0, 1));
  b.field("flow_mps", m.flow_mps, sim::Bounds::between(-20, 20));
  b.field("flow_bank_share", m.flow_bank_share, sim::Bounds::between(0, 1));
  b.field("flow_half_width_m", m.flow_half_width_m, sim::Bounds::between(0.01, 1000));
  b.field("flow_renewal_s", m.flow_renewal_s, sim::Bounds::between(0.01, 1000));
  b.field("lidar_reflectance", m.lidar_reflectance, sim::Bounds::between(-1, 1));
  b.field("refractive_index", m.refractive_index, sim::Bounds::between(0, 3));
  b.field("attenuation_per_m", m.attenuation_per_m, sim::Bounds::between(0, 1e4));
  b.field("foam_fraction", m.foam_fraction, sim::Bounds::between(0, 1));
  b.field("foam_scale_m", m.foam_scale_m, sim::Bounds::positive());
  b.field("foam_albedo", m.foam_albedo, sim::Bounds::between(0, 1));
  b.field("foam_lidar_reflectance", m.foam_lidar_reflectance, sim::Bounds::between(0, 1));
}

void bind(sim::Binder& b, FogOptions& f) {
  b.field("extinction_per_m", f.extinction_per_m, sim::Bounds::between(0, 100));
  b.field("scattering_albedo", f.scattering_albedo, sim::Bounds::between(0, 1));
  b.field("asymmetry", f.asymmetry, sim::Bounds::between(-0.99, 0.99));
}

void bind(sim::Binder& b, LampOptions& l) {
  b.field("spacing_m", l.spacing_m, sim::Bounds::atLeast(0));
  b.field("first_x_m", l.first_x_m);
  b.field("y_m", l.y_m);
  b.field("z_m", l.z_m);
  b.field("intensity_w_sr", l.intensity_w_sr, sim::Bounds::atLeast(0));
}

void bind(sim::Binder& b, TunnelOptions& t) {
  b.choice("shape", t.shape,
           {{"rectangular", TunnelShape::Rectangular}, {"horseshoe", TunnelShape::Horseshoe},
            {"circular", TunnelShape::Circular}});
  b.field("width_m", t.width_m, sim::Bounds::positive());
  b.field("height_m", t.height_m, sim::Bounds::positive());
  b.field("length_m", t.length_m, sim::Bounds::positive());
  b.field("segment_m", t.segment_m, sim::Bounds::positive());
  b.field("arch_segments", t.arch_segments, sim::Bounds::between(2, 512));
  b.field("water_depth_m", t.water_depth_m, sim::Bounds::atLeast(0));
}

void bind(sim::Binder& b, SurfaceMaterials& s) {
  b.field("floor", s.floor);
  b.field("walls", s.walls);
  b.field("ceiling", s.ceiling);
  b.field("water", s.water);
  b.field("invert", s.invert);
}

void bind(sim::Binder& b, MeshOptions& m) {
  b.field("file", m.file);
  b.stringMap("materials", m.materials);
  b.field("default_material", m.default_material);
  b.field("axis_height_m", m.axis_height_m);
  int limit = int(m.import_limit_s);
  b.field("import_limit_s", limit, sim::Bounds::between(1, 3600));
  m.import_limit_s = unsigned(std::clamp(limit, 1, 3600));
}
}  // namespace tunnelsim::render

namespace tunnelsim::sim {

void bind(Binder& b, render::SceneOptions& s) {
  b.section("tunnel", s.tunnel);
  b.section("surfaces", s.surfaces);
  b.section("mesh", s.mesh);
  b.map("materials", s.materials);
  b.field("ambient_irradiance_w_m2", s.ambient_irradiance_w_m2, Bounds::atLeast(0));
  b.section("lamps", s.lamps);
  b.section("fog", s.fog);
}

// ---- module options ----------------------------------------------------------------------

void bind(Binder& b, FacingStandoffs& f) {
  b.field("floor", f.floor, Bounds::atLeast(0));
  b.field("left_wall", f.left_wall, Bounds::atLeast(0));
  b.field("right_wall", f.right_wall, Bounds::atLeast(0));
  b.field("ceiling", f.ceiling, Bounds::atLeast(0));
}

void bind(Binder& b, QuadrotorOptions& f) {
  b.field("hover_s", f.hover_s, Bounds::between(0, 3600));
  b.field("drift_m", f.drift_m, Bounds::between(0, 1));
  b.field("height_wander_m", f.height_wander_m, Bounds::between(0, 1));
  b.field("wander_period_s", f.wander_period_s, Bounds::positive());
  b.field("attitude_oscillation_deg", f.attitude_oscillation_deg, Bounds::between(0, 10));
  b.field("attitude_oscillation_hz", f.attitude_oscillation_hz, Bounds::atLeast(0));
  b.field("motor_vibration_deg", f.motor_vibration_deg, Bounds::between(0, 1));
  b.field("motor_vibration_hz", f.motor_vibration_hz, Bounds::atLeast(0));
  b.field("draught_mps2", f.draught_mps2, Bounds::between(-5, 5));
  b.field("gust_mps2", f.gust_mps2, Bounds::between(0, 5));
  b.field("gust_period_s", f.gust_period_s, Bounds::positive());
}

namespace {
/// The gait's keys move a walker; a quadrotor's motion is its flight's.
void requireNoGait(Binder& b, const TrajectoryOptions& t) {
  const std::vector<std::pair<const char*, double>> gait = {
      {"sway_amplitude_m", t.sway_amplitude_m}, {"heave_amplitude_m", t.heave_amplitude_m},
      {"roll_amplitude_deg", t.roll_amplitude_deg}, {"nod_amplitude_deg", t.nod_amplitude_deg},
      {"surge_fraction", t.surge_fraction}};
  for (const auto& [key, value] : gait) {
    if (value != 0) {
      b.issue(b.raw(key), key, "expected 0 with carrier: quadrotor (a walker's gait; a flight's motion is set under flight:)");
    }
  }
}
}  // namespace

void bind(Binder& b, TrajectoryOptions& t) {
  b.choice("carrier", t.carrier, {{"walker", Carrier::Walker}, {"quadrotor", Carrier::Quadrotor}});
  b.section("flight", t.flight);
  b.choice("facing", t.facing,
           {{"floor", Facing::Floor}, {"left_wall", Facing::LeftWall},
            {"right_wall", Facing::RightWall}, {"ceiling", Facing::Ceiling}});
  b.field("standoff_m", t.standoff_m, Bounds::positive());
  b.section("standoff_by_facing_m", t.standoff_by_facing_m);
  b.field("start_x_m", t.start_x_m, Bounds::atLeast(0));
  b.field("lateral_offset_m", t.lateral_offset_m, Bounds::between(-1000, 1000));
  b.field("distance_m", t.distance_m, Bounds::atLeast(0));
  b.field("speed_mps", t.speed_mps, Bounds::positive());
  b.choice("profile", t.profile, {{"constant", SpeedProfile::Constant}, {"trapezoid", SpeedProfile::Trapezoid}});
  b.field("accel_mps2", t.accel_mps2, Bounds::positive());
  b.field("sway_amplitude_m", t.sway_amplitude_m, Bounds::atLeast(0));
  b.field("sway_frequency_hz", t.sway_frequency_hz, Bounds::atLeast(0));
  b.field("heave_amplitude_m", t.heave_amplitude_m, Bounds::atLeast(0));
  b.field("heave_frequency_hz", t.heave_frequency_hz, Bounds::atLeast(0));
  b.field("roll_amplitude_deg", t.roll_amplitude_deg, Bounds::between(0, 45));
  b.field("roll_frequency_hz", t.roll_frequency_hz, Bounds::atLeast(0));
  b.field("nod_amplitude_deg", t.nod_amplitude_deg, Bounds::between(0, 45));
  b.field("nod_frequency_hz", t.nod_frequency_hz, Bounds::atLeast(0));
  b.field("surge_fraction", t.surge_fraction, Bounds::between(0, 0.9));
  b.field("surge_frequency_hz", t.surge_frequency_hz, Bounds::atLeast(0));
  if (!b.reading()) return;
  if (t.carrier == Carrier::Quadrotor) requireNoGait(b, t);
  const bool still = t.carrier == Carrier::Walker || t.flight.hover_s == 0;
  if (t.distance_m == 0 && still) {
    b.issue(b.raw("distance_m"), "distance_m", "expected a distance > 0 (or a quadrotor's hover_s > 0)");
  }
}

void bind(Binder& b, AutoExposureOptions& a);

void bind(Binder& b, CameraOptions& c) {
  b.field("focal_length_mm", c.focal_length_mm, Bounds::positive());
  b.field("pixel_pitch_um", c.pixel_pitch_um, Bounds::positive());
  b.field("window_px", c.window_px, Bounds::between(64, 752));
  b.field("binning", c.binning, Bounds::between(1, 8));
  b.field("frame_rate_hz", c.frame_rate_hz, Bounds::between(1, 1000));
  b.field("exposure_s", c.exposure_s, Bounds::positive());
  b.field("analog_gain", c.analog_gain, Bounds::between(1, 16));
  b.field("f_number", c.f_number, Bounds::positive());
  b.field("lens_transmission", c.lens_transmission, Bounds::between(0, 1));
  b.field("quantum_efficiency", c.quantum_efficiency, Bounds::between(0, 1));
  b.field("wavelength_nm", c.wavelength_nm, Bounds::between(300, 1100));
  b.field("full_well_e", c.full_well_e, Bounds::positive());
  b.field("read_noise_e", c.read_noise_e, Bounds::atLeast(0));
  b.field("dark_current_e_per_s", c.dark_current_e_per_s, Bounds::atLeast(0));
  b.field("conversion_gain_dn_per_e", c.conversion_gain_dn_per_e, Bounds::positive());
  b.field("adc_bits", c.adc_bits, Bounds::between(8, 12));
  b.field("adc_companding", c.adc_companding);
  if (c.adc_companding && c.adc_bits != 10) {
    b.issue(b.raw("adc_companding"), "adc_companding", "expected adc_bits 10 with companding (12 bits into 10)");
  }
  b.field("render_samples_per_binned_px", c.render_samples_per_binned_px, Bounds::between(1, 16));
  b.field("surface_cache", c.surface_cache);
  b.choice("motion_blur", c.motion_blur, {{"image", MotionBlurMethod::Image}, {"renders", MotionBlurMethod::Renders}});
  b.field("motion_blur_px_per_sample", c.motion_blur_px_per_sample, Bounds::positive());
  b.field("motion_blur_max_samples", c.motion_blur_max_samples, Bounds::between(1, 64));
  b.section("auto_exposure", c.auto_exposure);
  if (c.binning % c.render_samples_per_binned_px != 0 || c.window_px % c.binning != 0) {
    b.issue(b.raw("render_samples_per_binned_px"), "render_samples_per_binned_px",
            fmt::format("expected a divisor of binning ({}), with window_px ({}) a multiple of binning",
                        c.binning, c.window_px));
  }
}

void bind(Binder& b, AutoExposureOptions& a) {
  b.field("aec", a.aec);
  b.field("agc", a.agc);
  b.field("brightness", a.brightness, Bounds::between(1, 64));
  b.field("exposure_max_rows", a.exposure_max_rows, Bounds::between(1, 32765));
  b.field("row_time_us", a.row_time_us, Bounds::positive());
  b.field("exposure_min_s", a.exposure_min_s, Bounds::positive());
  b.field("gain_max", a.gain_max, Bounds::between(16, 64));
  b.field("lag_frames", a.lag_frames, Bounds::between(1, 1000));
}

void bind(Binder& b, Px4FlowOptions& p) {
  b.field("search_size", p.search_size, Bounds::between(1, 16));
  b.field("feature_threshold", p.feature_threshold, Bounds::atLeast(0));
  b.field("value_threshold", p.value_threshold, Bounds::atLeast(0));
  b.field("gyro_compensation", p.gyro_compensation);
  b.field("gyro_compensation_threshold", p.gyro_compensation_threshold, Bounds::atLeast(0));
  b.field("focal_length_mm", p.focal_length_mm, Bounds::positive());
  b.field("gyro_read_after_frame_us", p.gyro_read_after_frame_us, Bounds::between(0, 100000));
}

void bind(Binder& b, KltOptions& k) {
  b.field("num_features", k.num_features, Bounds::between(1, 500));
  b.field("window_px", k.window_px, Bounds::between(3, 63));
  b.field("pyramid_levels", k.pyramid_levels, Bounds::between(0, 5));
  b.field("fast_threshold", k.fast_threshold, Bounds::between(1, 255));
  b.field("detection_bins", k.detection_bins, Bounds::between(1, 16));
  b.field("inlier_sigma", k.inlier_sigma, Bounds::positive());
}

void bind(Binder& b, FlowOptions& f) {
  b.choice("method", f.method, {{"px4flow", FlowMethodKind::Px4Flow}, {"klt", FlowMethodKind::Klt}});
  b.section("px4flow", f.px4flow);
  b.section("klt", f.klt);
}

void bind(Binder& b, LedOptions& l) {
  b.field("enabled", l.enabled);
  b.field("flux_lm", l.flux_lm, Bounds::atLeast(0));
  b.field("efficacy_lm_per_w", l.efficacy_lm_per_w, Bounds::positive());
  b.field("cos_exponent", l.cos_exponent, Bounds::between(0, 1000));
  b.field("offsets_m", l.offsets_m);
  if (b.reading() && l.offsets_m.size() > size_t(render::kMaxSpots)) {
    b.issue(b.raw("offsets_m"), "offsets_m", fmt::format("at most {} LEDs", render::kMaxSpots));
  }
}

void bind(Binder& b, StructuredLightOptions& s) {
  b.field("enabled", s.enabled);
  b.choice("pattern", s.pattern,
           {{"dot_grid", render::PatternKind::DotGrid}, {"speckle", render::PatternKind::Speckle},
            {"lines", render::PatternKind::Lines}});
  b.field("power_mw", s.power_mw, Bounds::atLeast(0));
  b.field("wavelength_nm", s.wavelength_nm, Bounds::between(350, 1100));
  b.field("doe_efficiency", s.doe_efficiency, Bounds::between(0, 1));
  b.field("zero_order_fraction", s.zero_order_fraction, Bounds::between(0, 1));
  b.field("filter_transmission", s.filter_transmission, Bounds::between(0, 1));
  b.field("quantum_efficiency", s.quantum_efficiency, Bounds::between(0, 1));
  b.field("laser_speckle", s.laser_speckle);
  b.field("pitch_deg", s.pitch_deg, Bounds::positive());
  b.field("spot_deg", s.spot_deg, Bounds::positive());
  b.field("fov_deg", s.fov_deg, Bounds::between(0.1, 150));
  b.field("offset_m", s.offset_m);
  b.field("tilt_deg", s.tilt_deg, Bounds::between(-80, 80));
  b.field("roll_deg", s.roll_deg, Bounds::between(-180, 180));
}

void bind(Binder& b, LidarOptions& l) {
  b.field("rate_hz", l.rate_hz, Bounds::between(0.1, 1000));
  b.field("noise_m", l.noise_m, Bounds::atLeast(0));
  b.field("min_range_m", l.min_range_m, Bounds::atLeast(0));
  b.field("max_range_m", l.max_range_m, Bounds::positive());
  b.field("calibration_scale", l.calibration_scale, Bounds::positive());
  b.field("calibration_offset_cm", l.calibration_offset_cm);
}

namespace {

/// A sensor's full scale is one of the part's few settings: anything else is an issue naming them.
void requireSetting(Binder& b, const std::string& key, double value, const std::vector<double>& settings,
                    const char* which) {
  if (!b.reading() || std::find(settings.begin(), settings.end(), value) != settings.end()) return;
  std::string list;
  for (size_t i = 0; i < settings.size(); ++i) {
    list += fmt::format("{}{}", i == 0 ? "" : i + 1 == settings.size() ? " or " : ", ", settings[i]);
  }
  b.issue(b.raw(key), key, fmt::format("expected {} ({})", list, which));
}

}  // namespace

void bind(Binder& b, GyroOptions& g) {
  b.field("noise_rad_s", g.noise_rad_s, Bounds::atLeast(0));
  b.field("bias_rad_s", g.bias_rad_s);
  b.field("temperature_degc", g.temperature_degc, Bounds::between(-40, 85));
  b.field("range_dps", g.range_dps);
  b.field("output_rate_hz", g.output_rate_hz, Bounds::between(0, 10000));
  b.field("bandwidth_hz", g.bandwidth_hz, Bounds::between(0, 1000));
  requireSetting(b, "range_dps", g.range_dps, {250, 500, 2000}, "the firmware's GYRO_SENS_DPS settings");
}

void bind(Binder& b, ImuOptions& a) {
  b.field("enabled", a.enabled);
  b.field("rate_hz", a.rate_hz, Bounds::between(1, 10000));
  b.field("noise_density_mps2_rt_hz", a.noise_density_mps2_rt_hz, Bounds::atLeast(0));
  b.field("bandwidth_hz", a.bandwidth_hz, Bounds::between(1, 10000));
  b.field("bias_sigma_mps2", a.bias_sigma_mps2, Bounds::between(0, 100));
  b.field("bias_walk_mps2_rt_s", a.bias_walk_mps2_rt_s, Bounds::between(0, 100));
  b.field("scale_error_sigma", a.scale_error_sigma, Bounds::between(0, 1));
  b.field("vibration_mps2", a.vibration_mps2, Bounds::between(0, 1000));
  b.field("vibration_hz", a.vibration_hz, Bounds::between(0, 10000));
  b.field("range_g", a.range_g);
  requireSetting(b, "range_g", a.range_g, {2, 4, 8, 16}, "the accelerometer's full-scale settings");
}

void bind(Binder& b, ModuleOptions& m) {
  b.section("camera", m.camera);
  b.section("flow", m.flow);
  b.choice("lighting", m.lighting,
           {{"custom", LightingPreset::Custom}, {"no_leds", LightingPreset::NoLeds},
            {"leds", LightingPreset::Leds}, {"structured_light", LightingPreset::StructuredLight},
            {"leds_and_structured_light", LightingPreset::LedsAndStructuredLight}});
  b.section("leds", m.leds);
  b.section("structured_light", m.structured_light);
  b.section("lidar", m.lidar);
  b.field("lidar_offset_m", m.lidar_offset_m);
  b.section("gyro", m.gyro);
  b.section("imu", m.imu);
  b.field("readout_rate_hz", m.readout_rate_hz, Bounds::between(0.1, 1000));
  b.field("i2c_read_bytes", m.i2c_read_bytes, Bounds::between(1, 255));
  const CameraOptions& c = m.camera;
  if (b.reading() && m.flow.method == FlowMethodKind::Px4Flow && c.window_px != 64 * c.binning) {
    b.issue(b.raw("camera"), "camera.window_px",
            fmt::format("the PX4Flow firmware computes flow on a 64x64 frame: window_px / binning must be 64, got "
                        "{} / {} (flow.method: klt takes other sizes)", c.window_px, c.binning));
  }
  b.field("i2c_clock_hz", m.i2c_clock_hz, Bounds::between(1000, 1e6));
  b.field("logger_clock_ppm", m.logger_clock_ppm, Bounds::between(-1000, 1000));
}

void bind(Binder& b, LidarFaults& f) {
  b.field("dropout_rate_hz", f.dropout_rate_hz, Bounds::atLeast(0));
  b.field("dropout_s", f.dropout_s, Bounds::atLeast(0));
  b.field("spike_probability", f.spike_probability, Bounds::between(0, 1));
  b.field("spike_extra_m", f.spike_extra_m, Bounds::atLeast(0));
  b.field("stuck_at_s", f.stuck_at_s);
  b.field("stuck_for_s", f.stuck_for_s, Bounds::atLeast(0));
  b.field("bias_drift_m_per_s", f.bias_drift_m_per_s, Bounds::between(-1, 1));
}

void bind(Binder& b, I2cFaults& f) {
  b.field("missed_read_probability", f.missed_read_probability, Bounds::between(0, 1));
  b.field("late_read_probability", f.late_read_probability, Bounds::between(0, 1));
  b.field("late_read_s", f.late_read_s, Bounds::between(0, 3600));
  b.field("read_jitter_s", f.read_jitter_s, Bounds::between(0, 3600));
}

void bind(Binder& b, Px4FlowFaults& f) {
  b.field("boot_time_s", f.boot_time_s, Bounds::between(0, 1e7));
  b.field("reboot_at_s", f.reboot_at_s);
  b.field("reboot_s", f.reboot_s, Bounds::between(0, 3600));
}

void bind(Binder& b, CameraFaults& f) {
  b.field("flash_rate_hz", f.flash_rate_hz, Bounds::atLeast(0));
  b.field("flash_s", f.flash_s, Bounds::atLeast(0));
  b.field("flash_gain", f.flash_gain, Bounds::between(0, 1e6));
  b.field("fog_start_s", f.fog_start_s);
  b.field("fog_per_s", f.fog_per_s, Bounds::atLeast(0));
  b.field("fog_max", f.fog_max, Bounds::between(0, 1));
  b.field("drop_probability", f.drop_probability, Bounds::between(0, 1));
}

void bind(Binder& b, GyroFaults& f) {
  b.field("stuck_at_s", f.stuck_at_s);
  b.field("stuck_for_s", f.stuck_for_s, Bounds::atLeast(0));
  b.field("bias_step_at_s", f.bias_step_at_s);
  b.field("bias_step_rad_s", f.bias_step_rad_s);
}

void bind(Binder& b, FaultOptions& f) {
  b.section("lidar", f.lidar);
  b.section("i2c", f.i2c);
  b.section("px4flow", f.px4flow);
  b.section("camera", f.camera);
  b.section("gyro", f.gyro);
}

void bind(Binder& b, EstimatorsOptions& e) {
  b.section("standard", e.standard);
  b.section("prediction", e.prediction);
  b.field("compare_velocity_readings", e.compare_velocity_readings);
  b.field("compare_gyro_compensation", e.compare_gyro_compensation);
  b.section("hold_last", e.hold_last);
  b.section("imu_prediction", e.imu_prediction);
  b.section("kalman", e.kalman);
}

// ---- the scenario ------------------------------------------------------------------------

namespace {

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({{source, e.mark.line + 1, "", "YAML syntax error: " + e.msg}});
  }
}

std::string readText(const std::string& path, const std::string& named_by) {
  std::ifstream in(path);
  if (!in) throw ConfigError({{named_by.empty() ? path : named_by, 0, "", fmt::format("cannot read '{}'", path)}});
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Reads a scene file into `scene`; problems go to `issues`.
void loadSceneFile(const std::string& path, render::SceneOptions& scene, std::vector<ConfigIssue>* issues) {
  try {
    const YAML::Node root = parse(readText(path, ""), path);
    if (!root.IsMap()) {
      issues->push_back({path, 1, "", "expected a map of scene keys"});
      return;
    }
    Binder sb = Binder::reader(root, path, "", issues);
    bind(sb, scene);
    sb.finish();
    if (!scene.mesh.file.empty() && fs::path(scene.mesh.file).is_relative()) {
      scene.mesh.file = (fs::path(path).parent_path() / scene.mesh.file).lexically_normal().string();
    }
  } catch (const ConfigError& e) {
    issues->insert(issues->end(), e.issues().begin(), e.issues().end());
  }
}

/// `scene:` is a file name, a map with `file:` and overrides of that file's values, or a
/// whole scene written inline (as `tunnelsim config` prints it).
void bindScene(Binder& b, ScenarioConfig& c, const std::string& base_dir, std::vector<ConfigIssue>* issues) {
  YAML::Node scene = b.raw("scene");
  if (!scene) {
    b.issue(scene, "scene", "missing: name a scene file (scene: path.yaml)");
    return;
  }
  const bool names_file = scene.IsScalar() || (scene.IsMap() && scene["file"]);
  if (names_file) {
    const YAML::Node file_node = scene.IsScalar() ? scene : scene["file"];
    if (!file_node.IsScalar()) {
      b.issue(file_node, "scene.file", "expected a file name");
      return;
    }
    const fs::path file = file_node.as<std::string>();
    const std::string path = (file.is_absolute() ? file : fs::path(base_dir) / file).lexically_normal().string();
    if (std::error_code ec; !fs::is_regular_file(path, ec)) {  // ec: a path the OS refuses is just unreadable
      b.issue(file_node, scene.IsScalar() ? "scene" : "scene.file", fmt::format("cannot read scene file '{}'", path));
      return;
    }
    c.scene_file = path;
    loadSceneFile(path, c.scene, issues);
  } else if (!scene.IsMap()) {
    b.issue(scene, "scene", "expected a file name, or a map of scene keys");
    return;
  }
  if (scene.IsMap()) {
    Binder ob = Binder::reader(scene, b.file(), "scene", issues);
    std::string ignored;
    ob.field("file", ignored);
    bind(ob, c.scene);
    ob.finish();
  }
}

}  // namespace

void bind(Binder& b, ScenarioConfig& c) {
  b.field("seed", c.seed);
  b.section("trajectory", c.trajectory);
  b.section("module", c.module);
  b.section("estimators", c.estimators);
  b.section("faults", c.faults);
}

static ScenarioConfig loadScenarioTextUnchecked(const std::string& text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = parse(text, source);
  if (!root.IsMap()) throw ConfigError({{source, 1, "", "expected a map of scenario keys"}});
  std::vector<ConfigIssue> issues;
  ScenarioConfig c;
  Binder b = Binder::reader(root, source, "", &issues);
  bindScene(b, c, base_dir, &issues);
  bind(b, c);
  b.finish();
  if (!issues.empty()) {
    std::stable_sort(issues.begin(), issues.end(), [](const ConfigIssue& x, const ConfigIssue& y) {
      return std::tie(x.file, x.line) < std::tie(y.file, y.line);
    });
    throw ConfigError(issues);
  }
  return c;
}

static render::SceneOptions loadSceneOptionsUnchecked(const std::string& path) {
  std::vector<ConfigIssue> issues;
  render::SceneOptions scene;
  if (std::error_code ec; !fs::is_regular_file(path, ec)) throw ConfigError({{path, 0, "", "cannot read scene file"}});
  loadSceneFile(path, scene, &issues);
  if (!issues.empty()) throw ConfigError(issues);
  return scene;
}

ScenarioConfig loadScenario(const std::string& path) {
  const std::string text = readText(path, "");
  return loadScenarioText(text, path, fs::path(path).parent_path().string());
}

void readEstimators(const YAML::Node& block, const std::string& source, EstimatorsOptions& options) {
  std::vector<ConfigIssue> issues;
  if (!block.IsMap()) throw ConfigError({{source, block.Mark().line + 1, "estimators", "expected a map of estimator sections"}});
  Binder b = Binder::reader(block, source, "estimators", &issues);
  bind(b, options);
  b.finish();
  if (!issues.empty()) throw ConfigError(issues);
}

EstimatorsOptions loadEstimators(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "estimators file");
  if (root.IsMap() && root["scene"]) return loadScenario(path).estimators;
  if (!root.IsMap() || !root["estimators"]) {
    throw ConfigError({{path, 1, "estimators", "expected a scenario, or a file with an estimators: block (a best.yaml)"}});
  }
  IssueList p{path, {}};
  p.unknownKeys(root, {"estimators"}, "");
  if (!p.issues.empty()) throw ConfigError(p.issues);
  EstimatorsOptions options;
  readEstimators(root["estimators"], path, options);
  return options;
}

YAML::Node estimatorsYaml(const EstimatorsOptions& options) {
  EstimatorsOptions copy = options;
  YAML::Node out(YAML::NodeType::Map);
  Binder w = Binder::writer(out);
  bind(w, copy);
  return out;
}

std::string dumpScenario(const ScenarioConfig& config) {
  ScenarioConfig copy = config;
  YAML::Node root(YAML::NodeType::Map);
  Binder w = Binder::writer(root);
  bind(w, copy);
  YAML::Node scene(YAML::NodeType::Map);
  Binder sw = Binder::writer(scene);
  bind(sw, copy.scene);
  root["scene"] = scene;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

ScenarioConfig loadScenarioText(const std::string& text, const std::string& source, const std::string& base_dir) {
  return reportingYamlShape(source, [&] { return loadScenarioTextUnchecked(text, source, base_dir); });
}

render::SceneOptions loadSceneOptions(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadSceneOptionsUnchecked(path); });
}

}  // namespace tunnelsim::sim
