#pragma once
// The measuring module as a whole: its camera, flow computation, lights, rangefinder, gyro,
// accelerometer, the Teensy that reads them over I2C, and what its parts cost.

#include <Eigen/Core>
#include <map>
#include <string>

#include "sim/module/camera_sensor.hpp"
#include "sim/module/gyro.hpp"
#include "sim/module/imu.hpp"
#include "sim/module/lidar.hpp"
#include "sim/module/lights.hpp"
#include "sim/module/parts.hpp"
#include "sim/module/px4flow_board.hpp"
#include "sim/world/trajectory.hpp"

namespace tunnelsim::sim {

/// A flow sensor on the module besides its own, facing a surface of its own: its camera and
/// flow, the rangefinder along its axis, and the lights it carries (they light its view only).
struct ExtraSensorOptions {
  Facing facing = Facing::Ceiling;              ///< the surface it looks at when the module is at rest
  Eigen::Vector3d offset_m{0.0, 0.0, 0.0};      ///< its lens from the module's lens, module camera frame
  CameraOptions camera;                         ///< its MT9V034 and lens (a PMW3901 brings its own)
  FlowOptions flow;                             ///< its flow computation
  GyroOptions gyro;                             ///< its PX4Flow's L3GD20
  LidarOptions lidar;                           ///< its own Lidar Lite, beside its lens as the module's
  LightingPreset lighting = LightingPreset::Leds;  ///< which of its lights are on
  LedOptions leds;                              ///< LEDs it carries
  StructuredLightOptions structured_light;      ///< laser pattern projector it carries
};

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
  PartsOptions parts;              ///< what each part costs in power and mass
  /// More flow sensors, by name, each facing a surface of its own (none: the module's one).
  std::map<std::string, ExtraSensorOptions> extra_sensors;
};

/// The camera the flow sensor looks through: the PX4Flow's MT9V034 and lens, or the PMW3901's own.
inline CameraOptions flowCamera(const ModuleOptions& m) {
  return m.flow.method == FlowMethodKind::Pmw3901 ? pmw3901Camera(m.flow.pmw3901, m.camera) : m.camera;
}

/// The camera an extra sensor's flow looks through.
inline CameraOptions flowCamera(const ExtraSensorOptions& s) {
  return s.flow.method == FlowMethodKind::Pmw3901 ? pmw3901Camera(s.flow.pmw3901, s.camera) : s.camera;
}

/// Where an extra sensor's camera sits in the module camera's frame, the module facing `module`.
Eigen::Isometry3d sensorMount(Facing module, const ExtraSensorOptions& sensor);

/// Which of the module's lights are on, after the lighting preset.
inline ModuleLights lightsOn(const ModuleOptions& m) { return lightsOn(m.lighting, m.leds, m.structured_light); }

}  // namespace tunnelsim::sim
