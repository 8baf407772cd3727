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
}  // namespace tunnelsim::estimator

namespace tunnelsim::sim {

void bind(Binder& b, EstimatorsOptions& e) {
  b.doc("\"standard\": the paper's s = Σ θ·r").section("standard", e.standard);
  b.doc("\"prediction\": the paper's prediction algorithm").section("prediction", e.prediction);
  b.doc("Also run \"prediction_<other reading>\": the prediction with the other velocity reading, so a table shows what the choice does.").field("compare_velocity_readings", e.compare_velocity_readings);
  b.doc("Also run every estimator with its gyro compensation the other way, as \"<name>_derotated\" (compensated, where it is not) or \"<name>_raw\": both readings from one flight's log.").field("compare_gyro_compensation", e.compare_gyro_compensation);
  b.doc("\"hold_last\"").section("hold_last", e.hold_last);
  b.doc("\"imu_prediction\"").section("imu_prediction", e.imu_prediction);
  b.doc("\"kalman\"").section("kalman", e.kalman);
}

}  // namespace tunnelsim::sim
