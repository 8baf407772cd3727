#pragma once
// The options of every estimator the module flies, as plain data. `tunnelsim flight-options
// SCENARIO_OR_BEST.yaml` writes a header that defines kFlightOptions from a scenario's or a
// tune's best.yaml `estimators:` block; without one, every estimator has its defaults.

#include "estimator/hold_last.hpp"
#include "estimator/imu_prediction.hpp"
#include "estimator/kalman.hpp"
#include "estimator/paper.hpp"

namespace tunnelsim::flight {

struct FlightOptions {
  estimator::MeasurementOptions standard;
  estimator::PredictionOptions prediction;
  estimator::HoldLastOptions hold_last;
  estimator::ImuPredictionOptions imu_prediction;
  estimator::KalmanOptions kalman;
};

}  // namespace tunnelsim::flight
