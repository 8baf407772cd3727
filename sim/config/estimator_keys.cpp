// The estimators' keys: every option of the algorithms run on the log.

#include "sim/config/keys.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tunnelsim::sim {

namespace {
const std::vector<std::pair<std::string, estimator::FlowAxis>> kAxes = {
    {"norm", estimator::FlowAxis::Norm}, {"x", estimator::FlowAxis::X}, {"y", estimator::FlowAxis::Y}};
}

}  // namespace tunnelsim::sim

namespace tunnelsim::estimator {
void bind(sim::Binder& b, MeasurementOptions& o) {
  b.doc("flow component used for θ").choice("axis", o.axis, sim::kAxes);
  b.doc("module calibration r = scale·raw + offset (cm)").field("range_scale", o.range_scale, sim::Bounds::positive());
  b.doc("module calibration offset (cm)").field("range_offset_cm", o.range_offset_cm);
  b.doc("subtract the gyro integral from the flow integral").field("gyro_compensation", o.gyro_compensation);
}

void bind(sim::Binder& b, PredictionOptions& o) {
  bind(b, o.measurement);
  b.doc("readouts with quality above it are measured").field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.doc("Good velocities remembered (j+1 in the paper), at most kMaxPredictionHistory. 10 at the module's 10 Hz readout is 1 s: two strides of a walking carrier (1.8 Hz), so a prediction does not extrapolate the surge of half a step.").field("history", o.history, sim::Bounds::between(1, kMaxPredictionHistory));
  b.doc("how predictions are combined").choice("combine", o.combine,
           {{"mean", PredictionCombine::Mean},
            {"median", PredictionCombine::Median},
            {"least_squares", PredictionCombine::LeastSquares}});
  b.doc("a predicted speed below zero becomes zero").field("clamp_negative", o.clamp_negative);
  b.doc("how v is read").choice("velocity", o.velocity,
           {{"read_interval", PredictionVelocity::ReadInterval},
            {"integration_timespan", PredictionVelocity::IntegrationTimespan}});
}

void bind(sim::Binder& b, HoldLastOptions& o) {
  bind(b, o.measurement);
  b.doc("readouts with quality above it are measured").field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
}

void bind(sim::Binder& b, ImuPredictionOptions& o) {
  bind(b, o.measurement);
  b.doc("readouts with quality above it are measured").field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.doc("Time constant of the bias estimate (s). Each good pair's b_obs carries the flow's speed noise divided by the interval (≈ 0.3 m/s² at 10 Hz); 10 s averages a hundred of them.").field("bias_time_s", o.bias_time_s, sim::Bounds::between(0.01, 1e6));
  b.doc("a bridged speed below zero becomes zero").field("clamp_negative", o.clamp_negative);
}

void bind(sim::Binder& b, KalmanOptions& o) {
  bind(b, o.measurement);
  b.doc("readouts with quality above it are measured").field("quality_threshold", o.quality_threshold, sim::Bounds::between(0, 255));
  b.doc("σ of the flow's speed at quality 255, all frames valid").field("flow_noise_mps", o.flow_noise_mps, sim::Bounds::between(1e-6, 1e3));
  b.doc("Lidar Lite v3: ±2.5 cm beyond 1 m (datasheet)").field("range_noise_m", o.range_noise_m, sim::Bounds::between(0, 10));
  b.doc("with the accelerometer: what it does not explain").field("accel_noise_mps2_rt_hz", o.accel_noise_mps2_rt_hz, sim::Bounds::between(1e-6, 1e3));
  b.doc("without it: the carrier's own changes of speed").field("motion_noise_mps2_rt_hz", o.motion_noise_mps2_rt_hz, sim::Bounds::between(1e-6, 1e3));
  b.doc("how fast the accelerometer's bias may wander").field("bias_walk_mps2_rt_s", o.bias_walk_mps2_rt_s, sim::Bounds::between(0, 1e3));
  b.doc("σ of the speed before the first measurement").field("initial_speed_sigma_mps", o.initial_speed_sigma_mps, sim::Bounds::between(0, 1e3));
  b.doc("σ of the bias before the first measurement").field("initial_bias_sigma_mps2", o.initial_bias_sigma_mps2, sim::Bounds::between(0, 1e3));
  b.doc("innovations beyond gate·√S are rejected").field("gate_sigma", o.gate_sigma, sim::Bounds::between(0.1, 1e3));
  b.doc("then the filter re-anchors on the measurement").field("max_rejections", o.max_rejections, sim::Bounds::between(1, 100000));
  b.doc("a speed or distance step below zero becomes zero").field("clamp_negative", o.clamp_negative);
}

void bind(sim::Binder& b, ExternalEstimatorOptions& o) {
  b.doc("a program and its arguments, started without a shell once per run; it reads one line per readout and answers one (protocol 1, docs/external_estimators.md)").field("command", o.command);
  b.doc("or a shared library with the C ABI of estimator/plugin_abi.h, loaded by path").field("plugin", o.plugin);
  b.doc("options given to it, each a key and a scalar; tune searches them").stringMap("options", o.options);
  b.doc("the folder it runs in and relative paths are read from; empty: the folder of the file that names it").field("working_dir", o.working_dir);
  b.doc("how long it may take to start or to answer one readout (s); then it is stopped and the run fails").field("timeout_s", o.timeout_s, sim::Bounds::positive());
  if (!b.reading()) return;
  if (o.command.empty() == o.plugin.empty()) {
    b.issue(b.raw(o.command.empty() ? "plugin" : "command"), o.command.empty() ? "command" : "plugin",
            "expected either command: [program, arguments...] or plugin: path.so, not both");
  }
  if (!o.command.empty() && o.command[0].empty()) b.issue(b.raw("command"), "command", "expected a program's name first");
}
}  // namespace tunnelsim::estimator

namespace tunnelsim::sim {

namespace {

/// An external estimator's name is a column and a file name: it must not be a built-in's.
void checkExternalNames(Binder& b, const EstimatorsOptions& e) {
  const std::vector<std::string> taken = estimator::builtInTrackNames();
  const YAML::Node node = b.raw("external");
  for (const auto& [name, options] : e.external) {
    const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!plain) {
      b.issue(node[name], "external." + name, "expected a name of lower-case letters, digits and _");
    } else if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
      b.issue(node[name], "external." + name, "a built-in estimator's name: name it otherwise");
    }
  }
}

}  // namespace

void bind(Binder& b, EstimatorsOptions& e) {
  b.doc("\"standard\": the paper's s = Σ θ·r").section("standard", e.standard);
  b.doc("\"prediction\": the paper's prediction algorithm").section("prediction", e.prediction);
  b.doc("Also run \"prediction_<other reading>\": the prediction with the other velocity reading, so a table shows what the choice does.").field("compare_velocity_readings", e.compare_velocity_readings);
  b.doc("Also run every estimator with its gyro compensation the other way, as \"<name>_derotated\" (compensated, where it is not) or \"<name>_raw\": both readings from one flight's log.").field("compare_gyro_compensation", e.compare_gyro_compensation);
  b.doc("\"hold_last\"").section("hold_last", e.hold_last);
  b.doc("\"imu_prediction\"").section("imu_prediction", e.imu_prediction);
  b.doc("\"kalman\"").section("kalman", e.kalman);
  b.doc("The user's own estimators by name, each a program or a plug-in, scored and tabled beside the built-ins (docs/external_estimators.md). None by default.").map("external", e.external);
  if (b.reading()) checkExternalNames(b, e);
}

}  // namespace tunnelsim::sim
