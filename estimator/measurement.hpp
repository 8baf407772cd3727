#pragma once
// What every estimator reads from one readout: the flow angle θ, the lidar range r, the time
// since the previous read Δt, and the accelerometer's velocity increment. Nothing here sees
// ground truth.

#include <cstdint>

#include "estimator/readout.hpp"

namespace tunnelsim::estimator {

/// Which flow component measures travel. `norm` is the path length in the image plane and does
/// not depend on how the module is turned about its optical axis.
enum class FlowAxis { Norm, X, Y };

/// Options shared by every estimator: how the log's raw values become an angle and a range.
struct MeasurementOptions {
  FlowAxis axis = FlowAxis::Norm;     ///< flow component used for θ
  Real range_scale = 1.07;          ///< module calibration r = scale·raw + offset (cm)
  Real range_offset_cm = -100.0;    ///< module calibration offset (cm)
  bool gyro_compensation = false;     ///< subtract the gyro integral from the flow integral
};

/// The range one readout's lidar gives (m): an autopilot's calibrated range_m as it is, else the
/// raw reading calibrated; 0 for no return (0) or a reading that calibrates to no range at all.
Real readoutRange_m(const Readout& r, const MeasurementOptions& options);

/// Turns one readout into the angle θ (rad) and tracks the last valid lidar range.
class Measurement {
 public:
  explicit Measurement(MeasurementOptions options = {}) : options_(options) {}
  Real angleRad(const Readout& r) const;
  /// Range in metres from this readout's lidar value (an autopilot's calibrated range_m as it
  /// is); a zero (no return) or a value that calibrates to no positive range keeps the last one.
  Real updateRange(const Readout& r);
  const MeasurementOptions& options() const { return options_; }

 private:
  MeasurementOptions options_;
  Real range_m_ = 0.0;
};

/// The time between the Teensy's reads: 0 for the first read, which has no predecessor.
class ReadInterval {
 public:
  int64_t next_us(const Readout& r) {
    const int64_t dt_us = started_ ? r.t_us - last_t_us_ : 0;
    started_ = true;
    last_t_us_ = r.t_us;
    return dt_us;
  }

 private:
  int64_t last_t_us_ = 0;
  bool started_ = false;
};

/// The paper's test of a readout worth measuring: quality above the threshold and at least one
/// valid frame in it.
inline bool goodFlow(const Readout& r, int quality_threshold) {
  return r.quality > quality_threshold && r.integration_timespan_us > 0;
}

/// Mean specific force along the camera's x axis (the tunnel axis, the direction of travel)
/// over the read interval dt_s, from the logged velocity increment; 0 without accelerometer.
inline Real meanForwardAccel_mps2(const Readout& r, Real dt_s) {
  return r.imu_samples > 0 && dt_s > 0 ? r.imu_dv_x_mps / dt_s : Real(0);
}

/// Flow sensors a module may carry, its own first (fixed, for the flight build's arrays).
constexpr int kMaxFlowSensors = 4;

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Consumes the next readout and returns the distance travelled so far (m).
  virtual Real update(const Readout& r) = 0;
  /// Whether it reads every sensor's row of a read itself (updateSensors); else it reads the
  /// row estimator::mergeByQuality picks.
  virtual bool fusesSensors() const { return false; }
  /// Consumes one read's rows, the module's own sensor first (n ≤ kMaxFlowSensors).
  virtual Real updateSensors(const Readout* rows, int n) { return n > 0 ? update(rows[0]) : 0; }
  /// No readout follows: an estimator that runs elsewhere (estimator/external.hpp) checks that it
  /// ended well.
  virtual void finish() {}
};

}  // namespace tunnelsim::estimator
