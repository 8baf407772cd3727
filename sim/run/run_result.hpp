#pragma once
// What one run produces: the module's log, the truth beside it, each estimator's track and
// score, and the diagnostics that say why a run went as it did.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "estimator/estimators.hpp"
#include "estimator/score.hpp"
#include "estimator/sensor_log.hpp"

namespace tunnelsim::sim {

/// Ground truth at one readout time.
struct TruthSample {
  int64_t t_us = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  double distance_m = 0;  ///< along the tunnel axis since the start
  double speed_mps = 0;
  double range_m = 0;     ///< camera to the surface along the optical axis
};

/// The camera's pose at a time, as a simulator's ground truth logs it.
struct PoseSample {
  int64_t t_us = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};
/// How often a run keeps its pose (the 100 Hz of an autopilot's local position estimate).
inline constexpr int64_t kPosePeriod_us = 10000;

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

/// An extra flow sensor's log and its flow's diagnostics.
struct SensorResult {
  std::string name;
  estimator::SensorLog log;
  FlowStats flow;
};

struct RunResult {
  estimator::SensorLog log;
  std::vector<SensorResult> extra_sensors;  ///< module.extra_sensors, by name: a row at each of the log's reads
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

/// The estimators run on the result's log (fused with the extra sensors' logs), each scored
/// against its truth (tracks and scores).
void scoreRun(const estimator::EstimatorsOptions& estimators, RunResult& result);
/// The flow's diagnostics from the log, and the camera frames' valid share.
FlowStats summariseFlow(const estimator::SensorLog& log, int64_t valid_frames, int64_t frames);

}  // namespace tunnelsim::sim
