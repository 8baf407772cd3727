#include "sim/run/scenario.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <random>

#include "render/water.hpp"
#include "estimator/sensor_log.hpp"
#include "sim/module/module_options.hpp"
#include "sim/module/pmw3901.hpp"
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

const char* facingName(Facing f) {
  switch (f) {
    case Facing::Floor: return "floor";
    case Facing::LeftWall: return "left_wall";
    case Facing::RightWall: return "right_wall";
    case Facing::Ceiling: return "ceiling";
  }
  return "";
}

/// The faced surface, from the axis point; throws when there is none, naming what the tunnel
/// offers from there instead.
render::RayHit facedSurface(const render::Scene& scene, const TrajectoryOptions& t) {
  const Eigen::Vector3d axis_point = axisPoint(scene, t);
  if (const auto hit = scene.raycast(axis_point, Trajectory::facingDirection(t.facing))) return *hit;
  std::string offered;
  for (Facing f : {Facing::Floor, Facing::LeftWall, Facing::RightWall, Facing::Ceiling}) {
    if (const auto hit = scene.raycast(axis_point, Trajectory::facingDirection(f))) {
      offered += fmt::format("{}{} ({}, {:.2f} m away)", offered.empty() ? "" : ", ", facingName(f),
                             scene.materialNames()[hit->material], hit->distance_m);
    }
  }
  throw ScenarioError(fmt::format(
      "scenario: trajectory.facing: {}: no surface that way from where the path starts (x = {:.2f}, y = {:.2f}, "
      "z = {:.2f} m: the tunnel's axis, moved lateral_offset_m across); from there this tunnel offers {}. Face one "
      "of those, or move the path (trajectory.lateral_offset_m)",
      facingName(t.facing), axis_point.x(), axis_point.y(), axis_point.z(),
      offered.empty() ? "no surface at all" : offered));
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

/// The trajectory plus one readout period to flush the last frames.
double runDuration_s(double trajectory_s, double readout_rate_hz) {
  const double readout_s = 1.0 / readout_rate_hz;
  return (std::ceil(trajectory_s / readout_s) + 1) * readout_s;
}

}  // namespace

/// An extra flow sensor's view: where it sits, what it sees through, the lights it carries.
struct Scenario::ExtraSensor {
  ExtraSensor(const std::string& name, const ExtraSensorOptions& options, const Trajectory& carrier, Facing facing)
      : name(name), options(options), trajectory(carrier, sensorMount(facing, options)), camera(flowCamera(options)) {}
  std::string name;
  ExtraSensorOptions options;
  MountedTrajectory trajectory;
  CameraSensor camera;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<ModuleLighting> lights;
  std::unique_ptr<Exposure> exposure;
};

Scenario::Scenario(ScenarioConfig config, render::GlWorkspace* workspace)
    : Scenario(std::move(config), workspace, nullptr) {}

Scenario::Scenario(ScenarioConfig config, render::GlWorkspaces& workspaces)
    : Scenario(std::move(config), &workspaces.at(0), &workspaces) {}

Scenario::Scenario(ScenarioConfig config, render::GlWorkspace* workspace, render::GlWorkspaces* workspaces)
    : config_(std::move(config)),
      scene_(render::buildScene(config_.scene)),
      camera_(flowCamera(config_.module)),
      lidar_targets_(scene_) {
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
                                                 camera_.options().surface_cache,
                                                 render::Renderer::kLampFieldTolerance, workspace);
  const ModuleOptions& m = config_.module;
  lights_ = std::make_unique<ModuleLighting>(m.lighting, m.leds, m.structured_light, camera_.options(), t.standoff(),
                                             config_.scene.ambient_irradiance_w_m2);
  exposure_ = std::make_unique<Exposure>(*renderer_, scene_, *trajectory_, *lights_, camera_, camera_.options(),
                                         faced_flow_mps_);
  addExtraSensors(workspaces);
}

void Scenario::addExtraSensors(render::GlWorkspaces* workspaces) {
  const ModuleOptions& m = config_.module;
  const TrajectoryOptions& t = config_.trajectory;
  for (const auto& [name, options] : m.extra_sensors) {
    auto x = std::make_unique<ExtraSensor>(name, options, *trajectory_, t.facing);
    const Eigen::Isometry3d T0 = x->trajectory.T_world_camera(0);
    const auto faced_by_it = scene_.raycast(T0.translation(), T0.linear().col(2));
    if (!faced_by_it) {
      throw ScenarioError(fmt::format("scenario: module.extra_sensors.{}: it faces no surface from where the path starts",
                                      name));
    }
    const CameraOptions& camera = x->camera.options();
    // A workspace draws for one renderer at a time: the module's own has the caller's first.
    x->renderer = std::make_unique<render::Renderer>(scene_, x->camera.renderIntrinsics(), 0.02, 500.0,
                                                     render::GlBackend::Auto, camera.surface_cache,
                                                     render::Renderer::kLampFieldTolerance,
                                                     workspaces ? &workspaces->at(1 + extras_.size()) : nullptr);
    x->lights = std::make_unique<ModuleLighting>(options.lighting, options.leds, options.structured_light, camera,
                                                 faced_by_it->distance_m, config_.scene.ambient_irradiance_w_m2);
    const double flow_mps = render::surfaceSpeed(scene_.materials()[faced_by_it->material], T0.translation().y());
    x->exposure = std::make_unique<Exposure>(*x->renderer, scene_, x->trajectory, *x->lights, x->camera, camera, flow_mps);
    extras_.push_back(std::move(x));
  }
}

Scenario::~Scenario() = default;

std::vector<PoseSample> Scenario::poses(int64_t period_us) const {
  const int64_t end_us = static_cast<int64_t>(std::llround(duration_s() * 1e6));
  std::vector<PoseSample> poses;
  for (int64_t t_us = 0; t_us <= end_us; t_us += period_us) poses.push_back({t_us, trajectory_->T_world_camera(t_us * 1e-6)});
  return poses;
}

double Scenario::duration_s() const {
  return runDuration_s(trajectory_->duration_s(), config_.module.readout_rate_hz);
}

int64_t Scenario::nominalFrames(const ScenarioConfig& c) {
  // Its timing needs no scene.
  const std::unique_ptr<Trajectory> trajectory = makeTrajectory(c.trajectory, Eigen::Vector3d::Zero(), c.seed);
  return static_cast<int64_t>(runDuration_s(trajectory->duration_s(), c.module.readout_rate_hz) *
                              flowCamera(c.module).frame_rate_hz);
}

Scenario::SensorView Scenario::view(double t_s, int settle_frames) {
  cv::RNG rng(streamSeed(config_.seed, "camera_noise"));
  SensorView v;
  const render::RenderedView* exposed = nullptr;
  for (int i = 0; i <= settle_frames; ++i) {
    exposed = &exposure_->at(t_s);
    v.frame = camera_.capture(exposed->radiance, rng);
  }
  v.native.radiance = exposed->radiance.clone();  // ours: the caller may keep it
  v.native.depth_m = exposed->depth_m.clone();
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

/// A flow sensor through one run: the PX4Flow board with its gyro, or a PMW3901 in its place.
struct FlowChip {
  FlowChip(const FlowOptions& flow, const GyroOptions& gyro_options, const GyroFaults& gyro_faults, uint64_t gyro_seed,
           const Px4FlowFaults& board_faults, double px4flow_frame_rate_hz)
      : gyro(gyro_options, gyro_faults, gyro_seed),
        gyro_output(gyro_options),
        // A PMW3901 in the PX4Flow's place: the board's faults are not its own.
        board(flow, gyro_options, flow.method == FlowMethodKind::Pmw3901 ? Px4FlowFaults{} : board_faults),
        pmw3901(flow.method == FlowMethodKind::Pmw3901 ? std::make_unique<Pmw3901>(flow.pmw3901) : nullptr) {
    board.settleGyro(gyro.steady(Eigen::Vector3d::Zero()), px4flow_frame_rate_hz);
  }
  /// A frame the sensor received at t, `depth_m` its view's depths, `trajectory` the path whose
  /// rates its gyro reads: whether its flow was valid.
  bool onFrame(int64_t t_us, const cv::Mat& frame, double exposure_s, const cv::Mat& depth_m, const Trajectory& trajectory) {
    if (pmw3901) {
      // Across a lost frame the chip compares the frames either side of it: dt spans the gap.
      const double dt_s = (t_us - last_frame_us) * 1e-6;
      last_frame_us = t_us;
      return pmw3901->onFrame(frame, exposure_s, dt_s, depth_m.at<float>(depth_m.rows / 2, depth_m.cols / 2)).tracked;
    }
    const double t_read = board.gyroReadTime_us(t_us) * 1e-6;
    const Eigen::Vector3d omega = gyro_output.at(t_read, [&](double s) { return trajectory.omega_camera(s); });
    const GyroRegisters registers = gyro.read(t_read, omega);
    return board.onFrame(t_us, frame, registers).quality > 0;
  }
  /// The logger's read at t: a PMW3901's burst, or the PX4Flow's integral frame (its read begun:
  /// the caller ends it, `board.endRead`, which leaves a board idle under a PMW3901 as it was).
  estimator::Readout read(int64_t t_us, int range_raw_cm) {
    if (!pmw3901) return toReadout(board.beginRead(), t_us, range_raw_cm);
    const estimator::Readout r = estimator::fromMotionBurst(pmw3901->readBurst(), t_us, last_read_us, range_raw_cm);
    last_read_us = t_us;
    return r;
  }
  Gyro gyro;
  GyroOutputFilter gyro_output;
  Px4FlowBoard board;
  std::unique_ptr<Pmw3901> pmw3901;  ///< the flow sensor, when it is a PMW3901 (the board is then idle)
  int64_t last_frame_us = 0, last_read_us = -1;  ///< the PMW3901's last frame and burst read
};

/// What an extra sensor carries through one run: its camera's noise, its gyro and board (or its
/// PMW3901), its lidar, and its log. Faults are the module's own sensor's only.
struct Scenario::ExtraRun {
  ExtraRun(const ScenarioConfig& c, const ExtraSensor& x)
      : camera_rng(streamSeed(c.seed, "sensors/" + x.name + "/camera_noise")),
        chip(x.options.flow, x.options.gyro, GyroFaults{}, streamSeed(c.seed, "sensors/" + x.name + "/gyro"),
             Px4FlowFaults{}, x.options.camera.frame_rate_hz),
        lidar(x.options.lidar, streamSeed(c.seed, "sensors/" + x.name + "/lidar"), LidarFaults{},
              streamSeed(c.seed, "sensors/" + x.name + "/faults/lidar"), streamSeed(c.seed, "sensors/" + x.name + "/lidar/glints")),
        lidar_us(periodUs(x.options.lidar.rate_hz)),
        next_frame_us(x.camera.framePeriod_us()) {}
  cv::RNG camera_rng;
  FlowChip chip;
  LidarLite lidar;
  const int64_t lidar_us;
  int64_t next_lidar_us = 0, next_frame_us;
  int range_raw_cm = 0;
  int64_t frames = 0, valid_frames = 0;
  cv::Mat frame;
  estimator::SensorLog log;
};

/// What the module carries through one run: its sensors, the board, the Teensy's reads, the
/// faults' own streams, and the bus between them.
struct Scenario::ModuleRun {
  ModuleRun(const ScenarioConfig& c)
      : camera_rng(streamSeed(c.seed, "camera_noise")),
        chip(c.module.flow, c.module.gyro, c.faults.gyro, streamSeed(c.seed, "gyro"), c.faults.px4flow,
             c.module.camera.frame_rate_hz),
        lidar(c.module.lidar, streamSeed(c.seed, "lidar"), c.faults.lidar, streamSeed(c.seed, "faults/lidar"),
              streamSeed(c.seed, "lidar/glints")),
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
  FlowChip chip;
  LidarLite lidar;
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
  std::vector<ExtraRun> extras;  ///< one for each extra sensor
};

void Scenario::captureExtraFrames(int64_t until_us, ExtraSensor& x, ExtraRun& run) {
  for (; run.next_frame_us <= until_us; run.next_frame_us += x.camera.framePeriod_us()) {
    const int64_t t_us = run.next_frame_us;
    const render::RenderedView& view = x.exposure->at(t_us * 1e-6);
    x.camera.capture(view.radiance, run.camera_rng, run.frame);
    ++run.frames;
    run.valid_frames += run.chip.onFrame(t_us, run.frame, x.camera.exposure_s(), view.depth_m, x.trajectory);
  }
}

void Scenario::readExtra(int64_t t_us, ExtraSensor& x, ExtraRun& run) {
  captureExtraFrames(t_us, x, run);
  for (; run.next_lidar_us <= t_us; run.next_lidar_us += run.lidar_us) {
    const double tl = run.next_lidar_us * 1e-6;
    run.range_raw_cm = run.lidar.measure(tl, lidar_targets_.at(x.trajectory.T_world_camera(tl), config_.module.lidar_offset_m, tl));
  }
  run.log.push_back(run.chip.read(t_us, run.range_raw_cm));
  run.chip.board.endRead(config_.module.i2c_read_bytes);  // on a bus of its own: over before the next frame
}

RunResult Scenario::run(const std::atomic<bool>* cancel, std::atomic<int64_t>* frames_done) {
  const int64_t end_us = static_cast<int64_t>(std::llround(duration_s() * 1e6));
  ModuleRun module(config_);
  for (const auto& x : extras_) module.extras.emplace_back(config_, *x);
  RunResult result;
  int64_t frame_us = camera_.framePeriod_us();
  for (int64_t t_us = frame_us; t_us <= end_us; t_us += frame_us) {
    if (cancel && cancel->load()) throw ScenarioCancelled();
    if (frames_done) frames_done->fetch_add(1, std::memory_order_relaxed);
    if (module.read_ends_us >= 0 && module.read_ends_us <= t_us) {
      module.chip.board.endRead(config_.module.i2c_read_bytes);
      module.read_ends_us = -1;
    }
    if (module.chip.board.rebootedBy(t_us)) camera_ = CameraSensor(config_.module.camera);
    if (module.chip.board.up(t_us)) captureFrame(t_us, module, result.times);
    frame_us = camera_.framePeriod_us();  // AEC has set the next exposure
    const auto t0 = Clock::now();
    logReads(std::min(t_us + frame_us, end_us + 1), module, result);
    result.times.other_s += seconds(t0, Clock::now());
    ++result.times.frames;
  }
  result.flow = summariseFlow(result.log, module.valid_frames, result.times.frames);
  for (size_t i = 0; i < extras_.size(); ++i) {
    ExtraRun& x = module.extras[i];
    const FlowStats flow = summariseFlow(x.log, x.valid_frames, x.frames);
    result.extra_sensors.push_back({extras_[i]->name, std::move(x.log), flow});
  }
  result.lidar.pulses = module.lidar_pulses;
  if (module.lidar_pulses > 0) result.lidar.no_return_fraction = double(module.lidar_zeros) / module.lidar_pulses;
  if (module.lidar_echoes > 0) result.lidar.mean_excess_m = module.lidar_excess_m / module.lidar_echoes;
  result.truth_distance_m = trajectory_->alongTrack(trajectory_->duration_s());
  result.mean_speed_mps = result.truth_distance_m / trajectory_->duration_s();
  result.surface_speed_mps = faced_flow_mps_;
  scoreRun(config_.estimators, result);
  return result;
}

void Scenario::captureFrame(int64_t t_us, ModuleRun& module, StageTimes& times) {
  const FaultOptions& faults = config_.faults;
  const double t = t_us * 1e-6;
  const auto t0 = Clock::now();
  const render::RenderedView& view = exposure_->at(t);
  const auto t1 = Clock::now();
  const double flash = module.flashes.active(t) ? faults.camera.flash_gain : 0.0;
  camera_.capture(faultedRadiance(view.radiance, flash, fogShare(faults.camera, t), faulted_), module.camera_rng,
                  module.frame);
  const auto t2 = Clock::now();
  if (!module.dropped(module.drop_rng)) {
    module.valid_frames += module.chip.onFrame(t_us, module.frame, camera_.exposure_s(), view.depth_m, *trajectory_);
  }
  const auto t3 = Clock::now();
  times.render_s += seconds(t0, t1);
  times.camera_s += seconds(t1, t2);
  times.flow_s += seconds(t2, t3);
}

void Scenario::fireLidar(int64_t t_us, ModuleRun& module) const {
  for (; module.next_lidar_us <= t_us; module.next_lidar_us += module.lidar_us) {
    const double tl = module.next_lidar_us * 1e-6;
    const LidarTarget target = lidar_targets_.at(trajectory_->T_world_camera(tl), config_.module.lidar_offset_m, tl);
    module.range_raw_cm = module.lidar.measure(tl, target);
    ++module.lidar_pulses;
    module.lidar_zeros += module.range_raw_cm == 0;
    if (module.lidar.lastEchoRange() > 0) {
      ++module.lidar_echoes;
      module.lidar_excess_m += module.lidar.lastEchoRange() - target.range_m;
    }
  }
}

void Scenario::logReads(int64_t before_us, ModuleRun& module, RunResult& result) {
  const ModuleOptions& m = config_.module;
  // Every read before the next frame sees the state this frame left.
  while (module.reads.next().t_us < before_us) {
    const ReadSchedule::Read read = module.reads.next();
    module.reads.advance();
    fireLidar(read.t_us, module);
    sumAccelerometer(read.t_us, module);
    if (read.missed || !module.chip.board.up(read.t_us)) continue;  // a NACK: the logger writes nothing
    if (module.read_ends_us >= 0) module.chip.board.endRead(m.i2c_read_bytes);  // the Teensy's Wire waits for it
    result.log.push_back(module.chip.read(read.t_us, module.range_raw_cm));
    module.read_ends_us = read.t_us + module.transfer_us;
    writeImuColumns(module.imu_sum, result.log.back());
    module.imu_sum = {};
    // The Teensy reads every sensor in the same pass: a row in each log at each read.
    for (size_t i = 0; i < extras_.size(); ++i) readExtra(read.t_us, *extras_[i], module.extras[i]);
    const double tr = read.t_us * 1e-6;
    const Eigen::Isometry3d Tr = trajectory_->T_world_camera(tr);
    result.truth.push_back({read.t_us, Tr.translation(), trajectory_->alongTrack(tr), trajectory_->speed(tr),
                            rangeAlong(scene_, Tr, Eigen::Vector3d::Zero())});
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

}  // namespace tunnelsim::sim
