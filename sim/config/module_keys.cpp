// The module's keys: its camera, flow, lights, lidar, gyro, accelerometer and bus, and the
// faults thrown at them.

#include "sim/config/keys.hpp"

#include "estimator/measurement.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tunnelsim::sim {

const std::vector<std::pair<std::string, LightingPreset>>& lightingNames() {
  static const std::vector<std::pair<std::string, LightingPreset>> names = {
      {"custom", LightingPreset::Custom}, {"no_leds", LightingPreset::NoLeds}, {"leds", LightingPreset::Leds},
      {"structured_light", LightingPreset::StructuredLight},
      {"leds_and_structured_light", LightingPreset::LedsAndStructuredLight}};
  return names;
}

void bind(Binder& b, AutoExposureOptions& a);

void bind(Binder& b, CameraOptions& c) {
  b.doc("M12 lens of the PX4Flow").field("focal_length_mm", c.focal_length_mm, Bounds::positive());
  b.doc("MT9V034 native pixel").field("pixel_pitch_um", c.pixel_pitch_um, Bounds::positive());
  b.doc("centred read-out window, native pixels").field("window_px", c.window_px, Bounds::between(64, 752));
  b.doc("row and column binning").field("binning", c.binning, Bounds::between(1, 8));
  b.doc("camera frames per second").field("frame_rate_hz", c.frame_rate_hz, Bounds::between(1, 1000));
  b.doc("integration time (fixed, or AEC's starting value)").field("exposure_s", c.exposure_s, Bounds::positive());
  b.doc("multiplies the conversion gain (fixed, or AGC's start)").field("analog_gain", c.analog_gain, Bounds::between(1, 16));
  b.doc("lens aperture").field("f_number", c.f_number, Bounds::positive());
  b.doc("The distance the lens is focused at (m, along its axis). A point at another depth draws a blur circle A·f·|d − s| / (d·(s − f)) on the sensor (a thin lens; A = f / f_number), and each sample is blurred by its own depth's. 0: every depth in focus, as a pinhole draws it.").field("focus_m", c.focus_m, Bounds::between(0, 1000));
  if (c.focus_m > 0 && c.focus_m <= c.focal_length_mm * 1e-3) {
    b.issue(b.raw("focus_m"), "focus_m", fmt::format("expected 0 or a distance beyond the focal length ({} mm)", c.focal_length_mm));
  }
  b.doc("The cos⁴ fall-off of a lens's illumination off its axis (natural vignetting): at the corners of the 256-pixel window 0.9 % behind the 16 mm lens, 6 % at 6 mm, 16 % at 3.6 mm. Off: every sample lit as on the axis.").field("natural_vignetting", c.natural_vignetting);
  b.doc("fraction of light through the lens and IR filter").field("lens_transmission", c.lens_transmission, Bounds::between(0, 1));
  b.doc("electrons per photon at the wavelength below").field("quantum_efficiency", c.quantum_efficiency, Bounds::between(0, 1));
  b.doc("effective wavelength (the sensor is monochrome)").field("wavelength_nm", c.wavelength_nm, Bounds::between(300, 1100));
  b.doc("saturation capacity per native pixel").field("full_well_e", c.full_well_e, Bounds::positive());
  b.doc("temporal dark noise σ per native pixel").field("read_noise_e", c.read_noise_e, Bounds::atLeast(0));
  b.doc("per native pixel").field("dark_current_e_per_s", c.dark_current_e_per_s, Bounds::atLeast(0));
  b.doc("10-bit DN per e⁻ at gain 1: full well fills the ADC").field("conversion_gain_dn_per_e", c.conversion_gain_dn_per_e, Bounds::positive());
  b.doc("ADC output resolution; the firmware keeps the top 8 bits").field("adc_bits", c.adc_bits, Bounds::between(8, 12));
  b.doc("The ADC digitises at 12 bits and compands the code into the 10-bit output (R0x1C = 3, which the PX4Flow firmware writes: \"12 bit adc for low light\"): dark signals at 4× the linear 10-bit resolution, bright ones compressed (adcCompand). Needs adc_bits 10.").field("adc_companding", c.adc_companding);
  if (c.adc_companding && c.adc_bits != 10) {
    b.issue(b.raw("adc_companding"), "adc_companding", "expected adc_bits 10 with companding (12 bits into 10)");
  }
  b.doc("Rendered samples per binned pixel along each axis: `binning` (default) draws every native pixel; 2 draws one sample per 2×2 native pixels (a quarter of the shading work, for batches: the texture is band-limited to the sample's footprint either way).").field("render_samples_per_binned_px", c.render_samples_per_binned_px, Bounds::between(1, 16));
  b.doc("Draw the surfaces from a surface cache (render/surface_cache.hpp): each material's noise baked in its own coordinates as the view passes (flat or curved, square on or oblique; moving water in its own frame), each sample the mean of its footprint. With one sample per binned pixel, what keeps the fine texture at a quarter of the shading.").field("surface_cache", c.surface_cache);
  b.doc("image: one render at mid-exposure blurred along the image motion (fast); renders: one render per sub-exposure (the reference: also right for what moves with the module, such as an LED's highlight).").choice("motion_blur", c.motion_blur, {{"image", MotionBlurMethod::Image}, {"renders", MotionBlurMethod::Renders}});
  b.doc("renders: one per this much image motion (native px)").field("motion_blur_px_per_sample", c.motion_blur_px_per_sample, Bounds::positive());
  b.doc("at most this many renders per frame (1: no motion blur, either method)").field("motion_blur_max_samples", c.motion_blur_max_samples, Bounds::between(1, 64));
  b.doc("on-chip exposure and gain control").section("auto_exposure", c.auto_exposure);
  if (c.binning % c.render_samples_per_binned_px != 0 || c.window_px % c.binning != 0) {
    b.issue(b.raw("render_samples_per_binned_px"), "render_samples_per_binned_px",
            fmt::format("expected a divisor of binning ({}), with window_px ({}) a multiple of binning",
                        c.binning, c.window_px));
  }
}

void bind(Binder& b, AutoExposureOptions& a) {
  b.doc("AEC: adjust the exposure time (firmware default on)").field("aec", a.aec);
  b.doc("AGC: adjust the analog gain once exposure is at a limit").field("agc", a.agc);
  b.doc("BRIGHT: target mean, in 64ths of full scale (20 → 80/255)").field("brightness", a.brightness, Bounds::between(1, 64));
  b.doc("EXPOSURE_MAX, in row times").field("exposure_max_rows", a.exposure_max_rows, Bounds::between(1, 32765));
  b.doc("one row: 2.5 ms frame / ~130 binned rows with blanking").field("row_time_us", a.row_time_us, Bounds::positive());
  b.doc("shortest exposure").field("exposure_min_s", a.exposure_min_s, Bounds::positive());
  b.doc("GAIN_MAX, in 16ths (the chip's register unit): 16 = 1×").field("gain_max", a.gain_max, Bounds::between(16, 64));
  b.doc("the loop closes 1/lag of the (log) error per frame").field("lag_frames", a.lag_frames, Bounds::between(1, 1000));
}

void bind(Binder& b, Px4FlowOptions& p) {
  b.doc("BFLOW_MAX_PIX: integer search range ±S").field("search_size", p.search_size, Bounds::between(1, 16));
  b.doc("BFLOW_F_THLD: minimum compute_diff of a tile").field("feature_threshold", p.feature_threshold, Bounds::atLeast(0));
  b.doc("BFLOW_V_THLD: a tile's best SAD must be below it").field("value_threshold", p.value_threshold, Bounds::atLeast(0));
  b.doc("BFLOW_GYRO_COM").field("gyro_compensation", p.gyro_compensation);
  b.doc("GYRO_COMP_THR, rad/s").field("gyro_compensation_threshold", p.gyro_compensation_threshold, Bounds::atLeast(0));
  b.doc("LENS_FOCAL_LEN: the firmware's focal length in pixels is this × (1000/24) in its own float arithmetic (6 µm pixels, binned 4×)").field("focal_length_mm", p.focal_length_mm, Bounds::positive());
  b.doc("The firmware reads the gyro at the top of its main loop, before it waits for the next frame: this long after the previous frame arrived (compute_flow, the integral, the I2C buffer). An estimate: under one 400 Hz frame period, since the firmware keeps 400 Hz.").field("gyro_read_after_frame_us", p.gyro_read_after_frame_us, Bounds::between(0, 100000));
}

void bind(Binder& b, KltOptions& k) {
  b.doc("features tracked").field("num_features", k.num_features, Bounds::between(1, 500));
  b.doc("LK window side").field("window_px", k.window_px, Bounds::between(3, 63));
  b.doc("LK maxLevel").field("pyramid_levels", k.pyramid_levels, Bounds::between(0, 5));
  b.doc("FAST corner threshold for re-detection").field("fast_threshold", k.fast_threshold, Bounds::between(1, 255));
  b.doc("re-detect in bins × bins cells, strongest corner per cell").field("detection_bins", k.detection_bins, Bounds::between(1, 16));
  b.doc("keep displacements within this many σ of the mean").field("inlier_sigma", k.inlier_sigma, Bounds::positive());
}

void bind(Binder& b, Pmw3901Options& p) {
  b.doc("Its pixel (assumed: the array's size is not public). The lens follows: 35 pixels across 42° (datasheet), a focal length of 45.6 pixels.").field("pixel_pitch_um", p.pixel_pitch_um, Bounds::positive());
  b.doc("its lens's aperture (assumed)").field("f_number", p.f_number, Bounds::positive());
  b.doc("frames per second in good light (assumed: its successor PAA3905's 126)").field("frame_rate_hz", p.frame_rate_hz, Bounds::between(1, 10000));
  b.doc("Longest shutter: in the dark the frames stretch to it (assumed: 20 ms, the PAA3905's 50 frames per second in super low light).").field("max_shutter_s", p.max_shutter_s, Bounds::between(1e-4, 1));
  b.doc("electrons per photon (assumed)").field("quantum_efficiency", p.quantum_efficiency, Bounds::between(0, 1));
  b.doc("saturation capacity per pixel (assumed); it fills the ADC").field("full_well_e", p.full_well_e, Bounds::positive());
  b.doc("temporal dark noise σ per pixel (assumed)").field("read_noise_e", p.read_noise_e, Bounds::atLeast(0));
  b.doc("The chip's motion counts per radian of image motion: PX4's driver divides the counts by 500 to get radians, and so does the log reader (a different value here is a scale error between the chip and that rule).").field("counts_per_rad", p.counts_per_rad, Bounds::positive());
  b.doc("largest image motion it tracks (datasheet: 7.4 rad/s): a frame that moved farther is lost").field("max_rate_rad_s", p.max_rate_rad_s, Bounds::positive());
  b.doc("nearest surface it measures (datasheet's working range: 80 mm to infinity); nearer, no motion").field("min_range_m", p.min_range_m, Bounds::atLeast(0));
  b.doc("image shifts it searches, ± pixels per frame (assumed; 7.4 rad/s at 126 frames per second is 2.7 pixels)").field("search_px", p.search_px, Bounds::between(1, 8));
  b.doc("a pixel is a feature when its steps to the right and down neighbours sum to this many 8-bit DN (assumed); SQUAL is the features / 4").field("feature_threshold_dn", p.feature_threshold_dn, Bounds::between(1, 510));
  b.doc("below this SQUAL a frame's motion is not counted (assumed, after the rule its successors' datasheets give)").field("squal_min", p.squal_min, Bounds::between(0, 255));
  b.doc("the clock the shutter register counts (assumed: its unit is not public)").field("shutter_clock_hz", p.shutter_clock_hz, Bounds::positive());
}

void bind(Binder& b, FlowOptions& f) {
  b.doc("px4flow (the PX4Flow's firmware), klt (PX4 Gazebo's tracker on the PX4Flow's camera) or pmw3901 (PixArt's chip with its own camera and lens in the PX4Flow's place: module.camera then only says how it is drawn)").choice("method", f.method, {{"px4flow", FlowMethodKind::Px4Flow}, {"klt", FlowMethodKind::Klt}, {"pmw3901", FlowMethodKind::Pmw3901}});
  b.doc("firmware parameters").section("px4flow", f.px4flow);
  b.doc("OpenCV tracker parameters").section("klt", f.klt);
  b.doc("PixArt PMW3901: a behaviour model (its algorithm is not public; docs/module_design.md says what is measured and what assumed)").section("pmw3901", f.pmw3901);
}

void bind(Binder& b, LedOptions& l) {
  b.doc("switched on (unless module.lighting says otherwise)").field("enabled", l.enabled);
  b.doc("luminous flux of each LED (XHP-50: ~2250 lm at 19 W)").field("flux_lm", l.flux_lm, Bounds::atLeast(0));
  b.doc("lumens per radiant watt of a white LED's spectrum").field("efficacy_lm_per_w", l.efficacy_lm_per_w, Bounds::positive());
  b.doc("beam I(θ) ∝ cos^n θ: 1 = bare die (120°), more = optic").field("cos_exponent", l.cos_exponent, Bounds::between(0, 1000));
  b.doc("from the lens, camera frame").field("offsets_m", l.offsets_m);
  if (b.reading() && l.offsets_m.size() > size_t(render::kMaxSpots)) {
    b.issue(b.raw("offsets_m"), "offsets_m", fmt::format("at most {} LEDs", render::kMaxSpots));
  }
}

void bind(Binder& b, StructuredLightOptions& s) {
  b.doc("switched on (unless module.lighting says otherwise)").field("enabled", s.enabled);
  b.doc("dot_grid, speckle or lines").choice("pattern", s.pattern,
           {{"dot_grid", render::PatternKind::DotGrid}, {"speckle", render::PatternKind::Speckle},
            {"lines", render::PatternKind::Lines}});
  b.doc("the laser diode's optical power (class 3R: ≤ 5 mW)").field("power_mw", s.power_mw, Bounds::atLeast(0));
  b.doc("red laser diode").field("wavelength_nm", s.wavelength_nm, Bounds::between(350, 1100));
  b.doc("share of the power the diffractive element puts in the pattern").field("doe_efficiency", s.doe_efficiency, Bounds::between(0, 1));
  b.doc("share left undiffracted, in one spot on the axis").field("zero_order_fraction", s.zero_order_fraction, Bounds::between(0, 1));
  b.doc("the lens's IR-block filter at the laser's wavelength").field("filter_transmission", s.filter_transmission, Bounds::between(0, 1));
  b.doc("MT9V034 at the laser's wavelength").field("quantum_efficiency", s.quantum_efficiency, Bounds::between(0, 1));
  b.doc("coherent light's grain, fixed to the surface").field("laser_speckle", s.laser_speckle);
  b.doc("angular spacing of dots or lines").field("pitch_deg", s.pitch_deg, Bounds::positive());
  b.doc("1σ angular size of a dot or line (divergence)").field("spot_deg", s.spot_deg, Bounds::positive());
  b.doc("full angle the pattern covers").field("fov_deg", s.fov_deg, Bounds::between(0.1, 150));
  b.doc("from the lens, camera frame").field("offset_m", s.offset_m);
  b.doc("turned about camera y, towards -x for > 0").field("tilt_deg", s.tilt_deg, Bounds::between(-80, 80));
  b.doc("the pattern turned about its own axis against the sensor's rows").field("roll_deg", s.roll_deg, Bounds::between(-180, 180));
}

void bind(Binder& b, LidarOptions& l) {
  b.doc("measurements per second").field("rate_hz", l.rate_hz, Bounds::between(0.1, 1000));
  b.doc("σ of the range noise (datasheet: ±2.5 cm)").field("noise_m", l.noise_m, Bounds::atLeast(0));
  b.doc("closer than this: no return (0)").field("min_range_m", l.min_range_m, Bounds::atLeast(0));
  b.doc("farther than this: no return (0)").field("max_range_m", l.max_range_m, Bounds::positive());
  b.doc("true_cm = scale·raw_cm + offset_cm").field("calibration_scale", l.calibration_scale, Bounds::positive());
  b.doc("(the module's calibration, inverted here)").field("calibration_offset_cm", l.calibration_offset_cm);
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
  b.doc("white noise σ per read (rad/s, before the register rounds it to digits)").field("noise_rad_s", g.noise_rad_s, Bounds::atLeast(0));
  b.doc("constant bias, camera frame (rad/s). The firmware learns a constant offset and removes it, with a time constant of 10,000 reads (25 s at 400 Hz); a board up for `faults.px4flow.boot_time_s` before the run has learnt it for that long.").field("bias_rad_s", g.bias_rad_s);
  b.doc("reported gyro temperature").field("temperature_degc", g.temperature_degc, Bounds::between(-40, 85));
  b.doc("GYRO_SENS_DPS (the firmware's 250, 500 or 2000 dps): the L3GD20 then reads at most 32767 digits of 8.75, 17.5 or 70 mdps, 1.147 × the setting.").field("range_dps", g.range_dps);
  b.doc("The L3GD20's output data rate and low-pass bandwidth as the firmware sets them (760 Hz, 30 Hz): its output lags a changing rate by about 1/(2π·30 Hz) ≈ 5 ms. 0: the true rate.").field("output_rate_hz", g.output_rate_hz, Bounds::between(0, 10000));
  b.doc("the L3GD20's output low-pass as the firmware sets it (0: the true rate)").field("bandwidth_hz", g.bandwidth_hz, Bounds::between(0, 1000));
  requireSetting(b, "range_dps", g.range_dps, {250, 500, 2000}, "the firmware's GYRO_SENS_DPS settings");
}

void bind(Binder& b, ImuOptions& a) {
  b.doc("an accelerometer on the module").field("enabled", a.enabled);
  b.doc("samples per second (the Teensy polls it)").field("rate_hz", a.rate_hz, Bounds::between(1, 10000));
  b.doc("MPU-6050: 400 µg/√Hz (datasheet)").field("noise_density_mps2_rt_hz", a.noise_density_mps2_rt_hz, Bounds::atLeast(0));
  b.doc("its digital low-pass setting (DLPF_CFG = 2)").field("bandwidth_hz", a.bandwidth_hz, Bounds::between(1, 10000));
  b.doc("turn-on bias per axis left after a level calibration").field("bias_sigma_mps2", a.bias_sigma_mps2, Bounds::between(0, 100));
  b.doc("the bias's random walk").field("bias_walk_mps2_rt_s", a.bias_walk_mps2_rt_s, Bounds::between(0, 100));
  b.doc("per-axis scale factor error").field("scale_error_sigma", a.scale_error_sigma, Bounds::between(0, 1));
  b.doc("vibration amplitude per axis: the carrier's steps, a UAV's motors").field("vibration_mps2", a.vibration_mps2, Bounds::between(0, 1000));
  b.doc("Its frequency; 0: the carrier's heel strikes, twice its gait's frequency (the trajectory's surge_frequency_hz, when it surges). A UAV's motors: 100–200 Hz.").field("vibration_hz", a.vibration_hz, Bounds::between(0, 10000));
  b.doc("full scale ±range_g (the part's 2, 4, 8 or 16 g)").field("range_g", a.range_g);
  requireSetting(b, "range_g", a.range_g, {2, 4, 8, 16}, "the accelerometer's full-scale settings");
}

void bind(Binder& b, PartCost& p) {
  b.doc("electrical power while the module runs (W)").field("power_w", p.power_w, Bounds::atLeast(0));
  b.doc("mass (g)").field("mass_g", p.mass_g, Bounds::atLeast(0));
}

void bind(Binder& b, PartsOptions& p) {
  b.doc("The PX4Flow board without its lens. Power: 115 mA at 5 V (PX4 user guide, PX4FLOW). Mass: an estimate (a 45.5 × 35 mm board with its parts and image sensor).").section("px4flow", p.px4flow);
  b.doc("An M12 lens with its share of the holder. An estimate: M12 lenses from 2.8 to 16 mm weigh a few grams; one mass for all.").section("lens", p.lens);
  b.doc("A PMW3901 breakout board in the PX4Flow's place (module.flow.method: pmw3901). Power: the chip draws under 9 mA in run mode (datasheet), here 9 mA at 3.3 V through the board's regulator. Mass: an estimate (a board of a few square centimetres; the lens is in the chip's package).").section("pmw3901", p.pmw3901);
  b.doc("Garmin Lidar Lite v3. Power: 135 mA at 5 V ranging continuously; mass 22 g (its operation manual's specifications).").section("lidar_lite_v3", p.lidar_lite_v3);
  b.doc("The Teensy logger with its accelerometer. An estimate (a 3.2 at 72 MHz draws a few tens of mA at 5 V; the board is a few grams).").section("logger", p.logger);
  b.doc("An LED's luminous flux per electrical watt at its drive: 118 for the XHP-50 (about 2250 lm at 19 W, its datasheet); a lower drive is more efficient, so this errs high on power.").field("led_lm_per_electrical_w", p.led_lm_per_electrical_w, Bounds::positive());
  b.doc("An LED on its star with its share of the heat sink and driver. An estimate.").field("led_mass_g", p.led_mass_g, Bounds::atLeast(0));
  b.doc("The laser module's optical power per electrical watt, with its driver. An estimate: a red diode at a few mW with a linear driver, about 5 %.").field("laser_wall_plug_efficiency", p.laser_wall_plug_efficiency, Bounds::between(0.001, 1));
  b.doc("The laser module with its diffractive element. An estimate.").field("laser_mass_g", p.laser_mass_g, Bounds::atLeast(0));
}

namespace {

/// The PX4Flow's firmware computes flow on a 64×64 frame.
void requirePx4FlowWindow(Binder& b, const FlowOptions& flow, const CameraOptions& c) {
  if (b.reading() && flow.method == FlowMethodKind::Px4Flow && c.window_px != 64 * c.binning) {
    b.issue(b.raw("camera"), "camera.window_px",
            fmt::format("the PX4Flow firmware computes flow on a 64x64 frame: window_px / binning must be 64, got "
                        "{} / {} (flow.method: klt takes other sizes)", c.window_px, c.binning));
  }
}

}  // namespace

void bind(Binder& b, ExtraSensorOptions& s) {
  b.doc("the surface it looks at when the module is at rest (its camera turned from the module's to face it)").choice("facing", s.facing, facingNames());
  b.doc("its lens from the module's lens, in the module camera's frame").field("offset_m", s.offset_m);
  b.doc("its MT9V034 and lens (a PMW3901 brings its own; this then only says how it is drawn)").section("camera", s.camera);
  b.doc("its flow computation").section("flow", s.flow);
  b.doc("its PX4Flow's L3GD20").section("gyro", s.gyro);
  b.doc("its own Lidar Lite v3, beside its lens as module.lidar_offset_m puts the module's").section("lidar", s.lidar);
  b.doc("which of the lights it carries are on").choice("lighting", s.lighting, lightingNames());
  b.doc("LEDs it carries: they light its view (and not the module's)").section("leds", s.leds);
  b.doc("laser pattern projector it carries").section("structured_light", s.structured_light);
  requirePx4FlowWindow(b, s.flow, s.camera);
}

void bind(Binder& b, ModuleOptions& m) {
  b.doc("MT9V034 and lens").section("camera", m.camera);
  b.doc("flow computation").section("flow", m.flow);
  b.doc("which module lights are on").choice("lighting", m.lighting, lightingNames());
  b.doc("LEDs on the module").section("leds", m.leds);
  b.doc("laser pattern projector on the module").section("structured_light", m.structured_light);
  b.doc("rangefinder").section("lidar", m.lidar);
  b.doc("from the lens, camera frame, parallel axis").field("lidar_offset_m", m.lidar_offset_m);
  b.doc("PX4Flow's L3GD20").section("gyro", m.gyro);
  b.doc("the Teensy's accelerometer").section("imu", m.imu);
  b.doc("Teensy reads the integral frame this often").field("readout_rate_hz", m.readout_rate_hz, Bounds::between(0.1, 1000));
  b.doc("Bytes the Teensy clocks out of register 0x16 per read: the whole padded frame (28) resets the sensor's accumulation, fewer leave it running (see IntegralAccumulator::read).").field("i2c_read_bytes", m.i2c_read_bytes, Bounds::between(1, 255));
  requirePx4FlowWindow(b, m.flow, m.camera);
  b.doc("SCL of the Teensy's bus: a read of n bytes lasts (3 + n)·9 bits (address, register, address again, the data, each with its ACK). 400 kHz is the PX4Flow's own setting; the Teensy's Wire library starts at 100 kHz, where a 28-byte read outlasts a 2.5 ms frame.").field("i2c_clock_hz", m.i2c_clock_hz, Bounds::between(1000, 1e6));
  b.doc("How much faster the Teensy's crystal runs than the PX4Flow's (each within ±30 ppm): the reads slide through the frames' phase instead of meeting every frame at the same instant.").field("logger_clock_ppm", m.logger_clock_ppm, Bounds::between(-1000, 1000));
  b.doc("What each part costs in power and mass: the parts table (a run reports the module's total in result.json)").section("parts", m.parts);
  b.doc("More flow sensors by name, each with its own mount, camera, flow, rangefinder and lights, each rendered and logged on its own (log_<name>.csv); the estimators fuse them with the module's own (docs/module_design.md). None: the module's one sensor.").map("extra_sensors", m.extra_sensors);
  if (b.reading() && m.extra_sensors.size() + 1 > size_t(estimator::kMaxFlowSensors)) {
    b.issue(b.raw("extra_sensors"), "extra_sensors",
            fmt::format("at most {} extra sensors (the estimators fuse up to {} in all)", estimator::kMaxFlowSensors - 1,
                        estimator::kMaxFlowSensors));
  }
}

void bind(Binder& b, LidarFaults& f) {
  b.doc("no-return bursts (water, a dark or glancing surface) start this often").field("dropout_rate_hz", f.dropout_rate_hz, Bounds::atLeast(0));
  b.doc("mean burst length (exponential)").field("dropout_s", f.dropout_s, Bounds::atLeast(0));
  b.doc("share of readings that return by a longer, multipath route").field("spike_probability", f.spike_probability, Bounds::between(0, 1));
  b.doc("the longest extra path (uniform from 0)").field("spike_extra_m", f.spike_extra_m, Bounds::atLeast(0));
  b.doc("from then the reading repeats the last value (< 0: never)").field("stuck_at_s", f.stuck_at_s);
  b.doc("for this long").field("stuck_for_s", f.stuck_for_s, Bounds::atLeast(0));
  b.doc("range bias growing over the run (the diode warming)").field("bias_drift_m_per_s", f.bias_drift_m_per_s, Bounds::between(-1, 1));
}

void bind(Binder& b, I2cFaults& f) {
  b.doc("the address is NACKed: no row, the sensor not reset").field("missed_read_probability", f.missed_read_probability, Bounds::between(0, 1));
  b.doc("the loop was busy (an SD card write) ...").field("late_read_probability", f.late_read_probability, Bounds::between(0, 1));
  b.doc("... for this long before the read").field("late_read_s", f.late_read_s, Bounds::between(0, 3600));
  b.doc("The loop's poll delay: each read comes a period plus U(0, jitter) after the previous one (`if (now − last ≥ period) { last = now; read(); }`), so the reads drift off a clock.").field("read_jitter_s", f.read_jitter_s, Bounds::between(0, 3600));
}

void bind(Binder& b, Px4FlowFaults& f) {
  b.doc("Time the board had been up when the run started: its uint32 µs clock wraps at 4294.97 s.").field("boot_time_s", f.boot_time_s, Bounds::between(0, 1e7));
  b.doc("a brown-out reset (< 0: never): counters and exposure restart").field("reboot_at_s", f.reboot_at_s);
  b.doc("from reset to the first frame; reads are NACKed meanwhile").field("reboot_s", f.reboot_s, Bounds::between(0, 3600));
}

void bind(Binder& b, CameraFaults& f) {
  b.doc("another lamp (a worker's torch, a photo flash) hits the view this often").field("flash_rate_hz", f.flash_rate_hz, Bounds::atLeast(0));
  b.doc("mean flash length (exponential)").field("flash_s", f.flash_s, Bounds::atLeast(0));
  b.doc("the view's radiance × (1 + gain) meanwhile: saturating").field("flash_gain", f.flash_gain, Bounds::between(0, 1e6));
  b.doc("the lens starts to fog then (< 0: never) ...").field("fog_start_s", f.fog_start_s);
  b.doc("... scattering this share of the image into a veil a second ...").field("fog_per_s", f.fog_per_s, Bounds::atLeast(0));
  b.doc("... up to this share").field("fog_max", f.fog_max, Bounds::between(0, 1));
  b.doc("frames the DMA loses: the firmware compares across the gap").field("drop_probability", f.drop_probability, Bounds::between(0, 1));
}

void bind(Binder& b, GyroFaults& f) {
  b.doc("the proof mass sticks (after a shock): every axis reads full scale ...").field("stuck_at_s", f.stuck_at_s);
  b.doc("... for this long").field("stuck_for_s", f.stuck_for_s, Bounds::atLeast(0));
  b.doc("the bias jumps then (a shock, a temperature step) ...").field("bias_step_at_s", f.bias_step_at_s);
  b.doc("... by this much, camera frame").field("bias_step_rad_s", f.bias_step_rad_s);
}

void bind(Binder& b, FaultOptions& f) {
  b.doc("the Lidar Lite's faults: dropouts, multipath spikes, a stuck reading, a drifting bias").section("lidar", f.lidar);
  b.doc("the Teensy's I2C reads: missed (NACKed), late and jittered reads").section("i2c", f.i2c);
  b.doc("the PX4Flow board: its clock's wrap after long uptime, a brown-out reboot").section("px4flow", f.px4flow);
  b.doc("the camera: flashes of another lamp, a fogging lens, frames the DMA drops").section("camera", f.camera);
  b.doc("the gyro: a proof mass stuck at full scale, a step in its bias").section("gyro", f.gyro);
}

}  // namespace tunnelsim::sim
