#pragma once
// One scenario: a module moving through a tunnel, every sensor of it, the log it writes, and
// the estimators scored against the truth.

#include <Eigen/Core>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimator/estimators.hpp"
#include "estimator/score.hpp"
#include "render/renderer.hpp"
#include "sim/module/camera_sensor.hpp"
#include "sim/module/faults.hpp"
#include "sim/module/gyro.hpp"
#include "sim/module/imu.hpp"
#include "sim/module/px4flow_board.hpp"
#include "sim/module/klt_flow.hpp"
#include "sim/module/lidar.hpp"
#include "sim/module/px4flow.hpp"
#include "sim/world/trajectory.hpp"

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

struct ModuleOptions {
  CameraOptions camera;            ///< MT9V034 and lens
  FlowOptions flow;                ///< flow computation
  LightingPreset lighting = LightingPreset::Custom;  ///< which module lights are on
  LedOptions leds;                 ///< LEDs on the module
  StructuredLightOptions structured_light;  ///< laser pattern projector on the module
  LidarOptions lidar;              ///< rangefinder
  Eigen::Vector3d lidar_offset_m{-0.04, 0.0, 0.0};  ///< from the lens, camera frame, parallel axis
  GyroOptions gyro;                ///< PX4Flow's L3GD20
  ImuOptions imu;                  ///< the Teensy's accelerometer
  double readout_rate_hz = 10.0;   ///< Teensy reads the integral frame this often
  /// Bytes the Teensy clocks out of register 0x16 per read: the whole padded frame (28) resets
  /// the sensor's accumulation, fewer leave it running (see IntegralAccumulator::read).
  int i2c_read_bytes = 28;
  /// SCL of the Teensy's bus: a read of n bytes lasts (3 + n)·9 bits (address, register,
  /// address again, the data, each with its ACK). 400 kHz is the PX4Flow's own setting; the
  /// Teensy's Wire library starts at 100 kHz, where a 28-byte read outlasts a 2.5 ms frame.
  double i2c_clock_hz = 400000.0;
  /// How much faster the Teensy's crystal runs than the PX4Flow's (each within ±30 ppm): the
  /// reads slide through the frames' phase instead of meeting every frame at the same instant.
  double logger_clock_ppm = 30.0;
};

using EstimatorsOptions = estimator::EstimatorsOptions;

struct ScenarioConfig {
  uint64_t seed = 1;                  ///< scenario seed; every random stream derives from it
  std::string scene_file;             ///< where the scene came from (for the record)
  render::SceneOptions scene;         ///< tunnel and materials
  TrajectoryOptions trajectory;       ///< ground-truth motion
  ModuleOptions module;               ///< the measuring module
  EstimatorsOptions estimators;       ///< algorithms run on the log
  FaultOptions faults;                ///< sensor and bus faults (none by default)
};

/// Ground truth at one readout time.
struct TruthSample {
  int64_t t_us = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  double distance_m = 0;  ///< along the tunnel axis since the start
  double speed_mps = 0;
  double range_m = 0;     ///< camera to the surface along the optical axis
};

struct FlowStats {
  double mean_quality = 0;             ///< mean reported quality over readouts
  double valid_readout_fraction = 0;   ///< readouts that contained at least one valid frame
  double valid_frame_fraction = 0;     ///< camera frames with quality > 0
  /// Σ|gyro integral| / Σ|flow integral| over readouts (x and y): the share of the
  /// uncompensated flow that is the module's own rotation (≈ 1 for a pure rotation).
  double rotation_share = 0;
};

struct LidarStats {
  int64_t pulses = 0;
  double no_return_fraction = 0;  ///< pulses that read 0: too weak a return, out of range, or a fault
  /// How much farther than the surface it faces the lidar's echoes said it was, on average over
  /// the pulses that returned (through water, the invert's echo pulls them deeper).
  double mean_excess_m = 0;
};

/// Wall time spent in each stage, summed over frames (seconds).
struct StageTimes {
  double render_s = 0, camera_s = 0, flow_s = 0, other_s = 0;
  int64_t frames = 0;
};

struct RunResult {
  estimator::SensorLog log;
  std::vector<TruthSample> truth;
  std::map<std::string, estimator::DistanceTrack> tracks;
  std::map<std::string, estimator::Score> scores;
  FlowStats flow;
  LidarStats lidar;
  StageTimes times;
  double truth_distance_m = 0;
  double mean_speed_mps = 0;       ///< the truth's distance over the trajectory's duration
  double surface_speed_mps = 0;    ///< the faced surface's own motion along the tunnel (water)
};

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by Scenario::run when its cancel flag is set.
struct ScenarioCancelled : std::exception {
  const char* what() const noexcept override { return "scenario cancelled"; }
};

class Scenario {
 public:
  /// Builds the scene, places the module and makes a renderer; throws ScenarioError.
  explicit Scenario(ScenarioConfig config);
  ~Scenario();

  const ScenarioConfig& config() const { return config_; }
  const Trajectory& trajectory() const { return *trajectory_; }
  const CameraSensor& camera() const { return camera_; }
  CameraSensor& camera() { return camera_; }
  /// Which module lights are on, after the lighting preset.
  struct ModuleLights {
    bool leds, structured_light;
  };
  ModuleLights lightsOn() const;
  /// Duration simulated: the trajectory plus one readout period to flush the last frames.
  double duration_s() const;

  /// Simulates the whole run; checks `cancel` every frame and throws ScenarioCancelled;
  /// counts each frame into `frames_done` when given.
  RunResult run(const std::atomic<bool>* cancel = nullptr, std::atomic<int64_t>* frames_done = nullptr);
  /// Camera frames in a run at the nominal frame rate (fewer when the exposure stretches them).
  int64_t nominalFrames() const { return nominalFrames(config_); }
  /// The same from a config alone, without building the scene or a renderer.
  static int64_t nominalFrames(const ScenarioConfig& config);
  /// What the camera sees at time t: radiance of the native window and the 8-bit frame.
  struct SensorView {
    render::RenderedView native;
    cv::Mat frame;
  };
  /// AEC/AGC first settle for `settle_frames` frames at that pose.
  SensorView view(double t_s, int settle_frames = 0);
  /// Runs the estimators on a log and scores them against the truth.
  void score(RunResult& result) const;

  /// The module's lights at a camera pose.
  render::Lighting lighting(const Eigen::Isometry3d& T_world_camera) const;
  void lighting(const Eigen::Isometry3d& T_world_camera, render::Lighting& into) const;
  /// Radiance over the exposure that ends at t, with motion blur; the view is kept by the
  /// scenario and valid until the next call.
  const render::RenderedView& exposeAt(double t_s);
  render::Renderer& renderer() { return *renderer_; }

 private:
  void exposeByRenders(double t_s);
  /// Adds the back-scatter of the module's lights in fog to the exposed view.
  void addFogVeil(double t_s);
  void exposeByImageBlur(double t_s);
  /// Sub-frame renders needed for the image motion during the exposure ending at t.
  int blurSamples(double t_s) const;
  /// What reaches the sensor of a laser watt, as a share of a watt of the camera's own
  /// effective wavelength (filter, QE and photons per joule at each wavelength).
  double cameraEquivalentLaserShare() const;
  /// Laser speckle at the render samples: (contrast, surface cell), from λ, F# and the pixel.
  std::pair<double, double> laserSpeckle() const;
  /// What the lidar's pulse meets along the camera's axis from `offset` (camera frame) at t:
  /// the surface, foam floating on it, or through water the invert under it.
  LidarTarget lidarTarget(const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& offset, double t_s) const;
  /// Whether foam covers the point `surface_m` (lateral position y) of material m at t (the
  /// renderer's foam field).
  bool onFoam(int material, const Eigen::Vector2d& surface_m, double y_m, double t_s) const;
  double rangeAlong(const Eigen::Isometry3d& T_world_camera, const Eigen::Vector3d& offset) const;
  static void summariseFlow(RunResult& result, int64_t valid_frames);
  struct ModuleRun;
  /// One camera frame through the camera, its faults, the gyro and the board.
  void captureFrame(int64_t t_us, ModuleRun& module, StageTimes& times);
  /// The Teensy's reads before `before_us`: the lidar readings, the I2C transfers, log and truth rows.
  void logReads(int64_t before_us, ModuleRun& module, RunResult& result) const;
  /// The Teensy's accelerometer samples up to `until_us`, summed.
  void sumAccelerometer(int64_t until_us, ModuleRun& module) const;

  ScenarioConfig config_;
  render::Scene scene_;
  CameraSensor camera_;
  std::unique_ptr<Trajectory> trajectory_;
  double faced_flow_mps_ = 0;  ///< the faced surface's own motion along the tunnel (water)
  std::vector<double> foam_levels_;  ///< per material: its foam field's threshold
  std::unique_ptr<render::Renderer> renderer_;
  render::RenderedView exposed_, sub_exposure_;  ///< kept between frames: no per-frame allocation
  render::Lighting lighting_;
  std::pair<double, double> speckle_;            ///< laserSpeckle(), worked out once
  cv::Mat blurred_laser_, laser_share_;          ///< image blur's laser buffers, kept between frames
  cv::Mat faulted_;                              ///< the view under a camera fault, kept between frames
};

}  // namespace tunnelsim::sim
