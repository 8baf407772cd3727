#pragma once
// Hold-last: the baseline the paper does not compare against.
//
//   good readout (quality > threshold):  s ← s + θ·r,   v ← θ·r / Δt
//   bad readout:                         s ← s + v·Δt
//
// Δt is the time since the previous read. Before the first good readout there is no v, and a
// bad readout adds what the sensor says (θ·r), as the prediction does.

#include "estimator/measurement.hpp"

namespace tunnelsim::estimator {

struct HoldLastOptions {
  MeasurementOptions measurement;  ///< how θ and r are read
  int quality_threshold = 100;     ///< readouts with quality above it are measured
};

class HoldLastEstimator final : public Estimator {
 public:
  explicit HoldLastEstimator(HoldLastOptions options = {}) : options_(options), measure_(options.measurement) {}
  Real update(const Readout& r) override;

 private:
  HoldLastOptions options_;
  Measurement measure_;
  ReadInterval interval_;
  Real distance_m_ = 0.0;
  Real speed_mps_ = 0.0;
  bool has_speed_ = false;
};

}  // namespace tunnelsim::estimator
