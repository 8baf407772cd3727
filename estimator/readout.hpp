#pragma once
// One readout as the module's Teensy holds it: the PX4Flow's i2c_integral_frame in SI units,
// the latest Lidar Lite reading and the accelerometer's sum since the previous read. Plain
// data, so the estimators that read it build as flight code (estimator/flight/).

#include <cstdint>

namespace tunnelsim::estimator {

/// The estimators' arithmetic: double on the host; the flight build may choose float
/// (TUNNELSIM_ESTIMATOR_FLOAT) for a Cortex-M4F, whose FPU has single precision only.
#ifdef TUNNELSIM_ESTIMATOR_FLOAT
using Real = float;
#else
using Real = double;
#endif

/// Which flow sensor wrote a readout's flow fields.
enum class FlowSensorKind : uint8_t { Px4Flow, Pmw3901 };

/// A PMW3901's motion burst (register 0x16) as the logger reads it: the motion counts summed
/// since the previous burst (the read clears them), surface quality, the frame's raw pixel
/// statistics and the shutter.
struct MotionBurst {
  uint8_t motion = 0;          ///< bit 7: motion since the previous read
  int16_t delta_x = 0;         ///< counts
  int16_t delta_y = 0;
  uint8_t squal = 0;           ///< surface quality: features in the last frame / 4
  uint8_t raw_data_sum = 0;    ///< Σ pixels / 1024
  uint8_t max_raw_data = 0;
  uint8_t min_raw_data = 0;
  uint16_t shutter = 0;        ///< exposure in chip clocks
};

/// One readout of the flow sensor, converted from its integer fields to SI units: the
/// PX4Flow's `i2c_integral_frame`, or what a PMW3901's motion burst gives the same fields
/// (estimator::fromMotionBurst).
struct Readout {
  int64_t t_us = 0;                         ///< logger time of the read
  uint16_t frame_count_since_last_readout = 0;
  Real pixel_flow_x_integral_rad = 0;       ///< int16 rad*10000 / 10000
  Real pixel_flow_y_integral_rad = 0;
  Real gyro_x_rate_integral_rad = 0;
  Real gyro_y_rate_integral_rad = 0;
  Real gyro_z_rate_integral_rad = 0;
  uint32_t integration_timespan_us = 0;     ///< time covered by valid frames only
  uint32_t sonar_timestamp_us = 0;
  Real ground_distance_m = 0;               ///< PX4Flow's own sonar (none on this module: 0)
  Real gyro_temperature_degc = 0;
  int quality = 0;                          ///< 0..255, mean over valid frames
  int range_raw_cm = 0;                     ///< Lidar Lite raw reading, 0 = no return
  /// A range an autopilot logged, already in metres and calibrated: used as it is, in place of
  /// the raw reading and the module's calibration (0: none in this row).
  Real range_m = 0;
  /// The Teensy's accelerometer: samples summed since the previous row (0: none, or a log
  /// written without the imu_* columns), and their sum × sample period, i.e. the velocity
  /// increment Σ f·Δt of the specific force f in the camera frame (m/s; gravity included).
  int imu_samples = 0;
  Real imu_dv_x_mps = 0, imu_dv_y_mps = 0, imu_dv_z_mps = 0;
  FlowSensorKind sensor = FlowSensorKind::Px4Flow;
  MotionBurst burst;  ///< the registers the flow fields came from (sensor == Pmw3901)
};

}  // namespace tunnelsim::estimator
