#pragma once
// One run: a module moving through a tunnel. The scenario builds the scene, the path and the
// module's parts, then drives them frame by frame; the parts' physics is theirs
// (sim/module/), the run's outputs are a RunResult (sim/run/run_result.hpp).

#include <atomic>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "render/gl_workspace.hpp"
#include "render/renderer.hpp"
#include "sim/config/scenario_config.hpp"
#include "sim/module/exposure.hpp"
#include "sim/module/lidar_target.hpp"
#include "sim/module/lights.hpp"
#include "sim/run/run_result.hpp"

namespace tunnelsim::sim {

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
  /// `workspace`: the GL context and compiled shaders to draw with, kept from run to run by
  /// whoever owns it (a batch worker); none: the scenario makes its own.
  explicit Scenario(ScenarioConfig config, render::GlWorkspace* workspace = nullptr);
  /// The same drawing with a worker's workspaces: the module's own sensor with the first, each
  /// extra sensor with one of its own after it.
  Scenario(ScenarioConfig config, render::GlWorkspaces& workspaces);
  ~Scenario();

  const ScenarioConfig& config() const { return config_; }
  const Trajectory& trajectory() const { return *trajectory_; }
  const CameraSensor& camera() const { return camera_; }
  CameraSensor& camera() { return camera_; }
  const ModuleLighting& lights() const { return *lights_; }
  Exposure& exposure() { return *exposure_; }
  render::Renderer& renderer() { return *renderer_; }
  /// Duration simulated: the trajectory plus one readout period to flush the last frames.
  double duration_s() const;
  /// The camera's pose every `period_us` from 0 to the run's end, as a simulator's ground truth
  /// logs it (run --ulog's flight.ulg).
  std::vector<PoseSample> poses(int64_t period_us = kPosePeriod_us) const;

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

 private:
  struct ModuleRun;
  struct ExtraSensor;
  struct ExtraRun;
  /// An extra sensor's frames up to `t_us`.
  void captureExtraFrames(int64_t t_us, ExtraSensor& sensor, ExtraRun& run);
  /// An extra sensor's read at `t_us`: its lidar's pulses up to then, and its row.
  void readExtra(int64_t t_us, ExtraSensor& sensor, ExtraRun& run);
  /// One camera frame through the camera, its faults, the gyro and the board.
  void captureFrame(int64_t t_us, ModuleRun& module, StageTimes& times);
  /// The Teensy's reads before `before_us`: the lidar readings, the I2C transfers, log and truth rows.
  void logReads(int64_t before_us, ModuleRun& module, RunResult& result);
  /// The lidar's pulses up to a read at `t_us`.
  void fireLidar(int64_t t_us, ModuleRun& module) const;
  /// The Teensy's accelerometer samples up to `until_us`, summed.
  void sumAccelerometer(int64_t until_us, ModuleRun& module) const;

  ScenarioConfig config_;
  render::Scene scene_;
  CameraSensor camera_;
  std::unique_ptr<Trajectory> trajectory_;
  double faced_flow_mps_ = 0;  ///< the faced surface's own motion along the tunnel (water)
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<ModuleLighting> lights_;
  std::unique_ptr<Exposure> exposure_;
  LidarTargeting lidar_targets_;
  cv::Mat faulted_;  ///< the view under a camera fault, kept between frames
  std::vector<std::unique_ptr<ExtraSensor>> extras_;  ///< module.extra_sensors, in name order
  Scenario(ScenarioConfig config, render::GlWorkspace* workspace, render::GlWorkspaces* workspaces);
  /// Sets up the extra sensors, each drawing with `workspaces` (from its second) if given.
  void addExtraSensors(render::GlWorkspaces* workspaces);
};

}  // namespace tunnelsim::sim
