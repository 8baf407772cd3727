#pragma once
// Sensor and bus faults (the scenario's `faults:`), each a physical failure of one part of the
// module, off by default. Each sensor draws its faults from its own stream ("faults/<sensor>"),
// so switching one fault on changes neither the healthy noise nor another fault's instants.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <cstdint>
#include <random>

namespace tunnelsim::sim {

/// Garmin Lidar Lite v3.
struct LidarFaults {
  double dropout_rate_hz = 0;     ///< no-return bursts (water, a dark or glancing surface) start this often
  double dropout_s = 0.3;         ///< mean burst length (exponential)
  double spike_probability = 0;   ///< share of readings that return by a longer, multipath route
  double spike_extra_m = 3.0;     ///< the longest extra path (uniform from 0)
  double stuck_at_s = -1;         ///< from then the reading repeats the last value (< 0: never)
  double stuck_for_s = 1e9;       ///< for this long
  double bias_drift_m_per_s = 0;  ///< range bias growing over the run (the diode warming)
};

/// The Teensy's reads of the PX4Flow over I2C.
struct I2cFaults {
  double missed_read_probability = 0;  ///< the address is NACKed: no row, the sensor not reset
  double late_read_probability = 0;    ///< the loop was busy (an SD card write) ...
  double late_read_s = 0.2;            ///< ... for this long before the read
  /// The loop's poll delay: each read comes a period plus U(0, jitter) after the previous one
  /// (`if (now − last ≥ period) { last = now; read(); }`), so the reads drift off a clock.
  double read_jitter_s = 0;
};

/// The PX4Flow board itself.
struct Px4FlowFaults {
  /// Time the board had been up when the run started: its uint32 µs clock wraps at 4294.97 s.
  double boot_time_s = 0;
  double reboot_at_s = -1;  ///< a brown-out reset (< 0: never): counters and exposure restart
  double reboot_s = 1.0;    ///< from reset to the first frame; reads are NACKed meanwhile
};

/// The MT9V034 camera.
struct CameraFaults {
  double flash_rate_hz = 0;       ///< another lamp (a worker's torch, a photo flash) hits the view this often
  double flash_s = 0.05;          ///< mean flash length (exponential)
  double flash_gain = 200.0;      ///< the view's radiance × (1 + gain) meanwhile: saturating
  double fog_start_s = -1;        ///< the lens starts to fog then (< 0: never) ...
  double fog_per_s = 0.05;        ///< ... scattering this share of the image into a veil a second ...
  double fog_max = 0.9;           ///< ... up to this share
  double drop_probability = 0;    ///< frames the DMA loses: the firmware compares across the gap
};

/// The PX4Flow's L3GD20 gyro.
struct GyroFaults {
  double stuck_at_s = -1;         ///< the proof mass sticks (after a shock): every axis reads full scale ...
  double stuck_for_s = 0.5;       ///< ... for this long
  double bias_step_at_s = -1;     ///< the bias jumps then (a shock, a temperature step) ...
  Eigen::Vector3d bias_step_rad_s{0.0, 0.02, 0.0};  ///< ... by this much, camera frame
};

struct FaultOptions {
  LidarFaults lidar;
  I2cFaults i2c;
  Px4FlowFaults px4flow;
  CameraFaults camera;
  GyroFaults gyro;
};

/// Whether t lies in [start, start + length) of a fault window that starts at start ≥ 0.
inline bool inWindow(double t_s, double start_s, double length_s) {
  return start_s >= 0 && t_s >= start_s && t_s < start_s + length_s;
}

/// Bursts that start as a Poisson process and last an exponential time. Asked in time order,
/// it draws each burst once, so its instants depend only on its seed.
class BurstProcess {
 public:
  BurstProcess(double rate_hz, double mean_s, uint64_t seed);
  /// Whether a burst covers t; t must not decrease from call to call.
  bool active(double t_s);

 private:
  void drawNext(double from_s);
  double rate_hz_, mean_s_;
  std::mt19937_64 rng_;
  double start_s_ = 0, end_s_ = 0;
};

/// The share of the image a fogged lens scatters into a uniform veil at t.
double fogShare(const CameraFaults& f, double t_s);

/// The view as the faulted camera receives it: a flash adds a saturating lamp, a fogged lens
/// scatters a share of the image into a uniform veil. Returns `radiance` itself when healthy,
/// else `scratch` filled.
const cv::Mat& faultedRadiance(const cv::Mat& radiance, double flash_gain, double fog_share, cv::Mat& scratch);

}  // namespace tunnelsim::sim
