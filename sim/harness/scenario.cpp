#include "sim/harness/scenario.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <random>

#include "render/fog.hpp"
#include "render/motion_blur.hpp"
#include "render/noise.hpp"
#include "render/water.hpp"
#include "sim/module/px4flow_i2c.hpp"
#include "sim/module/read_schedule.hpp"
#include "sim/random.hpp"

namespace tunnelsim::sim {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

int64_t periodUs(double rate_hz) { return static_cast<int64_t>(std::llround(1e6 / rate_hz)); }

/// Where the path starts from before it moves towards the faced surface: the tunnel's axis at
/// start_x, offset across it.
Eigen::Vector3d axisPoint(const render::Scene& scene, const TrajectoryOptions& t) {
  return {t.start_x_m, t.lateral_offset_m, scene.axisHeight()};
}

/// The faced surface, from the axis point; throws when there is none.
render::RayHit facedSurface(const render::Scene& scene, const TrajectoryOptions& t) {
  const Eigen::Vector3d axis_point = axisPoint(scene, t);
  const auto hit = scene.raycast(axis_point, Trajectory::facingDirection(t.facing));
  if (!hit) throw ScenarioError("scenario: no surface in the facing direction from the tunnel axis");
  return *hit;
}

/// Camera centre at t = 0: the axis point moved towards the faced surface until it is the
/// standoff away from it.
Eigen::Vector3d startPosition(const render::Scene& scene, const TrajectoryOptions& t, const render::RayHit& faced) {
  const double standoff = t.standoff();
  if (standoff >= faced.distance_m) {
    throw ScenarioError(fmt::format(
        "scenario: a standoff of {} m (trajectory.standoff_m or standoff_by_facing_m) puts the module "
        "beyond the tunnel axis (the faced surface is {:.3f} m from it)", standoff, faced.distance_m));
  }
  return axisPoint(scene, t) + (faced.distance_m - standoff) * Trajectory::facingDirection(t.facing);
}

}  // namespace

Scenario::Scenario(ScenarioConfig config)
    : config_(std::move(config)),
      scene_(render::buildScene(config_.scene)),
      camera_(config_.module.camera) {
  const TrajectoryOptions& t = config_.trajectory;
  const render::RayHit faced = facedSurface(scene_, t);
  trajectory_ = makeTrajectory(t, startPosition(scene_, t, faced), config_.seed);
  // Along the tunnel a procedural surface is one material: the one faced at the start.
  faced_flow_mps_ = render::surfaceSpeed(scene_.materials()[faced.material],
                                         trajectory_->T_world_camera(0).translation().y());
  const double end_x = t.start_x_m + t.distance_m;
  if (t.start_x_m < 0 || end_x > scene_.length()) {
    throw ScenarioError(fmt::format("scenario: the run spans x = {} .. {} m but the tunnel spans 0 .. {} m",
                                    t.start_x_m, end_x, scene_.length()));
  }
  renderer_ = std::make_unique<render::Renderer>(scene_, camera_.renderIntrinsics(), 0.02, 500.0, render::GlBackend::Auto,
                                                 config_.module.camera.surface_cache);
  for (const render::Material& m : scene_.materials()) {
    foam_levels_.push_back(render::patchThreshold(m.foam_fraction, render::kFoamLayer));
  }
  // Its statistics cost a few million noise samples: only for runs whose laser is on.
  if (config_.module.structured_light.laser_speckle && lightsOn().structured_light) speckle_ = laserSpeckle();
}

Scenario::~Scenario() = default;

namespace {
/// The trajectory plus one readout period to flush the last frames.
double runDuration_s(double trajectory_s, double readout_rate_hz) {
  const double readout_s = 1.0 / readout_rate_hz;
  return (std::ceil(trajectory_s / readout_s) + 1) * readout_s;
}
}  // namespace

double Scenario::duration_s() const {
  return runDuration_s(trajectory_->duration_s(), config_.module.readout_rate_hz);
}

int64_t Scenario::nominalFrames(const ScenarioConfig& c) {
  // Its timing needs no scene.
  const std::unique_ptr<Trajectory> trajectory = makeTrajectory(c.trajectory, Eigen::Vector3d::Zero(), c.seed);
  return static_cast<int64_t>(runDuration_s(trajectory->duration_s(), c.module.readout_rate_hz) *
                              c.module.camera.frame_rate_hz);
}

double LedOptions::intensity_w_sr() const {
  return flux_lm / efficacy_lm_per_w * (cos_exponent + 1) / (2 * M_PI);
}

Scenario::ModuleLights Scenario::lightsOn() const {
  const ModuleOptions& m = config_.module;
  switch (m.lighting) {
    case LightingPreset::Custom: return {m.leds.enabled, m.structured_light.enabled};
    case LightingPreset::NoLeds: return {false, false};
    case LightingPreset::Leds: return {true, false};
    case LightingPreset::StructuredLight: return {false, true};
    case LightingPreset::LedsAndStructuredLight: return {true, true};
  }
  return {false, false};
}

render::Lighting Scenario::lighting(const Eigen::Isometry3d& T_world_camera) const {
  render::Lighting light;
  lighting(T_world_camera, light);
  return light;
}

void Scenario::lighting(const Eigen::Isometry3d& T_world_camera, render::Lighting& light) const {
  light.spots.clear();  // keeps its capacity: no allocation from frame to frame
  light.projector.reset();
  light.ambient_irradiance_w_m2 = config_.scene.ambient_irradiance_w_m2;
  const LedOptions& leds = config_.module.leds;
  const ModuleLights on = lightsOn();
  if (on.leds) {
    for (const Eigen::Vector3d& offset : leds.offsets_m) {
      render::SpotLight spot;
      spot.p_world = T_world_camera * offset;
      spot.axis_world = T_world_camera.linear().col(2);
      spot.intensity_w_sr = leds.intensity_w_sr();
      spot.cos_exponent = leds.cos_exponent;
      light.spots.push_back(spot);
    }
  }
  if (on.structured_light) {
    const StructuredLightOptions& sl = config_.module.structured_light;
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
    const double seen = cameraEquivalentLaserShare();
    p.power_w = sl.power_mw * 1e-3 * sl.doe_efficiency * seen;
    p.zero_order_w = sl.power_mw * 1e-3 * sl.zero_order_fraction * seen;
    if (sl.laser_speckle) std::tie(p.speckle_contrast, p.speckle_cell_m) = speckle_;
    light.projector = p;
  }
}

double Scenario::cameraEquivalentLaserShare() const {
  const StructuredLightOptions& sl = config_.module.structured_light;
  const CameraOptions& c = config_.module.camera;
  // The camera model counts every watt as light of its effective wavelength through its lens
  // transmission and QE; a laser watt carries λ_laser/λ_camera as many photons, and passes the
  // IR-block filter and the silicon at the laser's own wavelength.
  return sl.filter_transmission / c.lens_transmission * sl.quantum_efficiency / c.quantum_efficiency *
         sl.wavelength_nm / c.wavelength_nm;
}

std::pair<double, double> Scenario::laserSpeckle() const {
  const StructuredLightOptions& sl = config_.module.structured_light;
  const CameraOptions& c = config_.module.camera;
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
  const double sample_on_surface_m = binned_m / k * config_.trajectory.standoff() / (c.focal_length_mm * 1e-3);
  const double amplitude = binned_contrast / render::binnedNoiseStdRatio(k, render::kSpeckleLayer);
  return {amplitude, sample_on_surface_m};
}

int Scenario::blurSamples(double t_s) const {
  const CameraOptions& c = config_.module.camera;
  if (c.motion_blur_max_samples <= 1) return 1;
  // Image motion over the exposure, in native pixels: translation across the line of sight
  // over the range, plus rotation.
  const Eigen::Isometry3d T0 = trajectory_->T_world_camera(t_s - camera_.exposure_s());
  const Eigen::Isometry3d T1 = trajectory_->T_world_camera(t_s);
  const Eigen::Vector3d move_camera = T1.linear().transpose() * (T1.translation() - T0.translation());
  const double range = std::max(rangeAlong(T1, Eigen::Vector3d::Zero()), 0.05);
  const double turn = Eigen::AngleAxisd(T0.linear().transpose() * T1.linear()).angle();
  const double blur_px = camera_.nativeIntrinsics().fx * (move_camera.head<2>().norm() / range + turn);
  return std::clamp(static_cast<int>(std::ceil(blur_px / c.motion_blur_px_per_sample)), 1,
                    c.motion_blur_max_samples);
}

const render::RenderedView& Scenario::exposeAt(double t_s) {
  if (config_.module.camera.motion_blur == MotionBlurMethod::Renders) {
    exposeByRenders(t_s);
  } else {
    exposeByImageBlur(t_s);
  }
  addFogVeil(t_s);
  return exposed_;
}

void Scenario::addFogVeil(double t_s) {
  const render::FogOptions& fog = config_.scene.fog;
  if (fog.extinction_per_m <= 0) return;
  // The LEDs' light the air scatters back over the view: the same over every pixel of a view
  // a few degrees wide, so one path along the optical axis, to the surface at its centre.
  const double t_mid = t_s - 0.5 * camera_.exposure_s();
  const Eigen::Isometry3d T_mid = trajectory_->T_world_camera(t_mid);
  lighting(T_mid, lighting_);
  const cv::Mat& depth = exposed_.depth_m;
  const double range = depth.at<float>(depth.rows / 2, depth.cols / 2);
  exposed_.radiance += cv::Scalar(render::backscatterVeil(fog, lighting_, T_mid, range));
}

void Scenario::exposeByRenders(double t_s) {
  const int samples = blurSamples(t_s);
  const double exposure = camera_.exposure_s();
  for (int i = 0; i < samples; ++i) {
    const double t = samples == 1 ? t_s : t_s - exposure + (i + 0.5) * exposure / samples;
    const Eigen::Isometry3d T = trajectory_->T_world_camera(t);
    lighting(T, lighting_);
    renderer_->render(T, lighting_, i == 0 ? exposed_ : sub_exposure_, t);
    if (i > 0) exposed_.radiance += sub_exposure_.radiance;
  }
  if (samples > 1) exposed_.radiance /= samples;
}

namespace {

/// The straight image motion that blurs as the exposure's path does: the box with the path's
/// second moment along its main axis, from samples at the midpoints of 8 sub-exposures. For a
/// straight path at constant speed that is the path itself; a vibration faster than the
/// exposure, which the path's ends miss, blurs over √6 times its amplitude.
template <class Pixel>
Eigen::Vector2d exposureMotion(const Pixel& pixel, double t0, double t1) {
  constexpr int n = 8;
  std::array<Eigen::Vector2d, n> p;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    p[i] = pixel(t0 + (i + 0.5) * (t1 - t0) / n);
    mean += p[i] / n;
  }
  Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : p) moment += (q - mean) * (q - mean).transpose() / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(moment);
  // n midpoints of a box of length L have a variance of L²·(n² − 1) / (12·n²).
  const double length = std::sqrt(12.0 * std::max(axes.eigenvalues()(1), 0.0) * n * n / (n * n - 1));
  return length * axes.eigenvectors().col(1);
}

}  // namespace

void Scenario::exposeByImageBlur(double t_s) {
  const double exposure = camera_.exposure_s();
  const double t_mid = t_s - 0.5 * exposure;
  const Eigen::Isometry3d T_mid = trajectory_->T_world_camera(t_mid);
  lighting(T_mid, lighting_);
  renderer_->render(T_mid, lighting_, sub_exposure_, t_mid);
  if (config_.module.camera.motion_blur_max_samples <= 1) {
    std::swap(exposed_, sub_exposure_);
    return;
  }
  // The surface point at the image centre mid-exposure (its depth from the render), carried
  // by its surface if that moves, seen from the poses that open and close the exposure: its
  // image motion is the view's.
  const render::Intrinsics& k = renderer_->intrinsics();
  const cv::Mat& depth = sub_exposure_.depth_m;
  const double z = depth.at<float>(depth.rows / 2, depth.cols / 2);
  const Eigen::Vector3d p_world = T_mid * Eigen::Vector3d(0, 0, z);
  auto pixel = [&](double t) {
    const Eigen::Vector3d carried = p_world + Eigen::Vector3d::UnitX() * (faced_flow_mps_ * (t - t_mid));
    const Eigen::Vector3d p = trajectory_->T_world_camera(t).inverse() * carried;
    return Eigen::Vector2d(k.fx * p.x() / p.z(), k.fy * p.y() / p.z());
  };
  const Eigen::Vector2d motion = exposureMotion(pixel, t_s - exposure, t_s);
  if (sub_exposure_.laser_irradiance.empty()) {
    render::blurAlongMotion(sub_exposure_.radiance, motion, exposed_.radiance);
  } else {
    // The laser pattern moves with the module, its speckle and the surface under it do not:
    // blur the rest of the light and the laser's surface response, not its irradiance.
    const cv::Mat& irradiance = sub_exposure_.laser_irradiance;
    cv::multiply(irradiance, sub_exposure_.laser_response, laser_share_);
    cv::subtract(sub_exposure_.radiance, laser_share_, sub_exposure_.radiance);
    render::blurAlongMotion(sub_exposure_.radiance, motion, exposed_.radiance);
    render::blurAlongMotion(sub_exposure_.laser_response, motion, blurred_laser_);
    cv::multiply(irradiance, blurred_laser_, laser_share_);
    cv::add(exposed_.radiance, laser_share_, exposed_.radiance);
  }
  sub_exposure_.depth_m.copyTo(exposed_.depth_m);
}

double Scenario::rangeAlong(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset) const {
  const auto hit = scene_.raycast(T * offset, T.linear().col(2));
  return hit ? hit->distance_m : std::numeric_limits<double>::infinity();
}

bool Scenario::onFoam(int material, const Eigen::Vector2d& surface_m, double y_m, double t_s) const {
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

LidarTarget Scenario::lidarTarget(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset, double t_s) const {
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

Scenario::SensorView Scenario::view(double t_s, int settle_frames) {
  cv::RNG rng(streamSeed(config_.seed, "camera_noise"));
  SensorView v;
  for (int i = 0; i <= settle_frames; ++i) {
    const render::RenderedView& exposed = exposeAt(t_s);
    v.frame = camera_.capture(exposed.radiance, rng);
  }
  v.native.radiance = exposed_.radiance.clone();  // ours: the caller may keep it
  v.native.depth_m = exposed_.depth_m.clone();
  return v;
}

namespace {

/// The row's accelerometer columns, at the resolution the logger writes them.
void writeImuColumns(const ImuSum& sum, estimator::Readout& r) {
  r.imu_samples = sum.samples;
  r.imu_dv_x_mps = estimator::loggedImuDv(sum.dv_mps.x());
  r.imu_dv_y_mps = estimator::loggedImuDv(sum.dv_mps.y());
  r.imu_dv_z_mps = estimator::loggedImuDv(sum.dv_mps.z());
}

/// The view as the faulted camera receives it: a flash adds a saturating lamp, a fogged lens
/// scatters a share of the image into a uniform veil. Returns `radiance` itself when healthy.
const cv::Mat& faultedRadiance(const cv::Mat& radiance, double flash_gain, double fog_share, cv::Mat& scratch) {
  if (flash_gain == 0 && fog_share == 0) return radiance;
  const double veil = fog_share > 0 ? cv::mean(radiance)[0] : 0.0;
  radiance.convertTo(scratch, -1, (1 + flash_gain) * (1 - fog_share), (1 + flash_gain) * fog_share * veil);
  return scratch;
}

/// The accelerometer as fitted to this carrier: unless set, it shakes at the gait's heel strikes.
ImuOptions accelerometerOf(const ScenarioConfig& c) {
  ImuOptions o = c.module.imu;
  if (o.vibration_hz <= 0) {
    const TrajectoryOptions& t = c.trajectory;
    o.vibration_hz = t.surge_fraction > 0 ? 2.0 * t.surge_frequency_hz : 0.0;
  }
  return o;
}

}  // namespace

/// What the module carries through one run: its sensors, the board, the Teensy's reads, the
/// faults' own streams, and the bus between them.
struct Scenario::ModuleRun {
  ModuleRun(const ScenarioConfig& c)
      : camera_rng(streamSeed(c.seed, "camera_noise")),
        gyro(c.module.gyro, c.faults.gyro, streamSeed(c.seed, "gyro")),
        gyro_output(c.module.gyro),
        lidar(c.module.lidar, streamSeed(c.seed, "lidar"), c.faults.lidar, streamSeed(c.seed, "faults/lidar"),
              streamSeed(c.seed, "lidar/glints")),
        board(c.module.flow, static_cast<int16_t>(std::lround(c.module.gyro.temperature_degc * 100)), c.faults.px4flow),
        reads(c.module.readout_rate_hz, c.module.logger_clock_ppm, c.faults.i2c, streamSeed(c.seed, "faults/i2c")),
        flashes(c.faults.camera.flash_rate_hz, c.faults.camera.flash_s, streamSeed(c.seed, "faults/flash")),
        drop_rng(streamSeed(c.seed, "faults/frame_drop")),
        dropped(c.faults.camera.drop_probability),
        transfer_us(transferDuration_us(c.module.i2c_read_bytes, c.module.i2c_clock_hz)),
        lidar_us(periodUs(c.module.lidar.rate_hz)),
        accelerometer(accelerometerOf(c), streamSeed(c.seed, "imu")),
        imu_us(c.module.imu.enabled ? periodUs(c.module.imu.rate_hz) : 0),
        next_imu_us(imu_us) {}
  cv::RNG camera_rng;
  Gyro gyro;
  GyroOutputFilter gyro_output;
  int64_t last_frame_us = 0;  ///< the previous frame's arrival: the firmware reads the gyro after it
  LidarLite lidar;
  Px4FlowBoard board;
  ReadSchedule reads;
  BurstProcess flashes;
  std::mt19937_64 drop_rng;
  std::bernoulli_distribution dropped;
  const int64_t transfer_us, lidar_us;
  int64_t next_lidar_us = 0;
  int64_t lidar_pulses = 0, lidar_zeros = 0, lidar_echoes = 0;
  double lidar_excess_m = 0;  ///< Σ over the echoes of how much farther than the surface they said
  Accelerometer accelerometer;
  const int64_t imu_us;       ///< 0: no accelerometer
  int64_t next_imu_us;        ///< the first sample one period in
  ImuSum imu_sum;             ///< what the Teensy has summed since its last row
  int64_t read_ends_us = -1;  ///< -1: the bus is idle
  int range_raw_cm = 0;
  int64_t valid_frames = 0;
  cv::Mat frame;
};

RunResult Scenario::run(const std::atomic<bool>* cancel, std::atomic<int64_t>* frames_done) {
  const int64_t end_us = static_cast<int64_t>(std::llround(duration_s() * 1e6));
  ModuleRun module(config_);
  RunResult result;
  int64_t frame_us = camera_.framePeriod_us();
  for (int64_t t_us = frame_us; t_us <= end_us; t_us += frame_us) {
    if (cancel && cancel->load()) throw ScenarioCancelled();
    if (frames_done) frames_done->fetch_add(1, std::memory_order_relaxed);
    if (module.read_ends_us >= 0 && module.read_ends_us <= t_us) {
      module.board.endRead(config_.module.i2c_read_bytes);
      module.read_ends_us = -1;
    }
    if (module.board.rebootedBy(t_us)) camera_ = CameraSensor(config_.module.camera);
    if (module.board.up(t_us)) captureFrame(t_us, module, result.times);
    frame_us = camera_.framePeriod_us();  // AEC has set the next exposure
    const auto t0 = Clock::now();
    logReads(std::min(t_us + frame_us, end_us + 1), module, result);
    result.times.other_s += seconds(t0, Clock::now());
    ++result.times.frames;
  }
  summariseFlow(result, module.valid_frames);
  result.lidar.pulses = module.lidar_pulses;
  if (module.lidar_pulses > 0) result.lidar.no_return_fraction = double(module.lidar_zeros) / module.lidar_pulses;
  if (module.lidar_echoes > 0) result.lidar.mean_excess_m = module.lidar_excess_m / module.lidar_echoes;
  result.truth_distance_m = trajectory_->alongTrack(trajectory_->duration_s());
  result.mean_speed_mps = result.truth_distance_m / trajectory_->duration_s();
  result.surface_speed_mps = faced_flow_mps_;
  score(result);
  return result;
}

void Scenario::captureFrame(int64_t t_us, ModuleRun& module, StageTimes& times) {
  const FaultOptions& faults = config_.faults;
  const double t = t_us * 1e-6;
  const auto t0 = Clock::now();
  const render::RenderedView& view = exposeAt(t);
  const auto t1 = Clock::now();
  const double flash = module.flashes.active(t) ? faults.camera.flash_gain : 0.0;
  camera_.capture(faultedRadiance(view.radiance, flash, fogShare(faults.camera, t), faulted_), module.camera_rng,
                  module.frame);
  const auto t2 = Clock::now();
  // The firmware read the gyro's register at the top of the loop that waited for this frame.
  const int64_t read_us = std::min(t_us, module.last_frame_us + config_.module.flow.px4flow.gyro_read_after_frame_us);
  module.last_frame_us = t_us;
  const double t_read = read_us * 1e-6;
  const Eigen::Vector3d omega =
      module.gyro_output.at(t_read, [this](double s) { return trajectory_->omega_camera(s); });
  const GyroRates rates = module.gyro.read(t_read, omega);
  if (!module.dropped(module.drop_rng)) module.valid_frames += module.board.onFrame(t_us, module.frame, rates).quality > 0;
  const auto t3 = Clock::now();
  times.render_s += seconds(t0, t1);
  times.camera_s += seconds(t1, t2);
  times.flow_s += seconds(t2, t3);
}

void Scenario::logReads(int64_t before_us, ModuleRun& module, RunResult& result) const {
  const ModuleOptions& m = config_.module;
  // Every read before the next frame sees the state this frame left.
  while (module.reads.next().t_us < before_us) {
    const ReadSchedule::Read read = module.reads.next();
    module.reads.advance();
    for (; module.next_lidar_us <= read.t_us; module.next_lidar_us += module.lidar_us) {
      const double tl = module.next_lidar_us * 1e-6;
      const LidarTarget target = lidarTarget(trajectory_->T_world_camera(tl), m.lidar_offset_m, tl);
      module.range_raw_cm = module.lidar.measure(tl, target);
      ++module.lidar_pulses;
      module.lidar_zeros += module.range_raw_cm == 0;
      if (module.lidar.lastEchoRange() > 0) {
        ++module.lidar_echoes;
        module.lidar_excess_m += module.lidar.lastEchoRange() - target.range_m;
      }
    }
    sumAccelerometer(read.t_us, module);
    if (read.missed || !module.board.up(read.t_us)) continue;  // a NACK: the logger writes nothing
    if (module.read_ends_us >= 0) module.board.endRead(m.i2c_read_bytes);  // the Teensy's Wire waits for it
    result.log.push_back(toReadout(module.board.beginRead(), read.t_us, module.range_raw_cm));
    writeImuColumns(module.imu_sum, result.log.back());
    module.imu_sum = {};
    module.read_ends_us = read.t_us + module.transfer_us;
    const double tr = read.t_us * 1e-6;
    const Eigen::Isometry3d Tr = trajectory_->T_world_camera(tr);
    result.truth.push_back({read.t_us, Tr.translation(), trajectory_->alongTrack(tr), trajectory_->speed(tr),
                            rangeAlong(Tr, Eigen::Vector3d::Zero())});
  }
}

void Scenario::sumAccelerometer(int64_t until_us, ModuleRun& module) const {
  if (module.imu_us == 0) return;
  const double period_s = module.imu_us * 1e-6;
  for (; module.next_imu_us <= until_us; module.next_imu_us += module.imu_us) {
    const double t = module.next_imu_us * 1e-6;
    module.imu_sum.dv_mps += module.accelerometer.sample(t, trajectory_->specificForce_camera(t)) * period_s;
    ++module.imu_sum.samples;
  }
}

void Scenario::summariseFlow(RunResult& result, int64_t valid_frames) {
  double quality_sum = 0, rotation = 0, flow = 0;
  int valid_readouts = 0;
  for (const estimator::Readout& r : result.log) {
    quality_sum += r.quality;
    valid_readouts += r.frame_count_since_last_readout > 0;
    rotation += std::hypot(r.gyro_x_rate_integral_rad, r.gyro_y_rate_integral_rad);
    flow += std::hypot(r.pixel_flow_x_integral_rad, r.pixel_flow_y_integral_rad);
  }
  if (flow > 0) result.flow.rotation_share = rotation / flow;
  if (!result.log.empty()) {
    result.flow.mean_quality = quality_sum / result.log.size();
    result.flow.valid_readout_fraction = double(valid_readouts) / result.log.size();
  }
  if (result.times.frames > 0) result.flow.valid_frame_fraction = double(valid_frames) / result.times.frames;
}

void Scenario::score(RunResult& result) const {
  estimator::ReferenceTrack reference;
  for (const TruthSample& s : result.truth) {
    reference.t_us.push_back(s.t_us);
    reference.distance_m.push_back(s.distance_m);
  }
  result.tracks = estimator::runEstimators(config_.estimators, result.log);
  for (const auto& [name, track] : result.tracks) {
    result.scores[name] = estimator::score(track, reference);
  }
}

}  // namespace tunnelsim::sim
