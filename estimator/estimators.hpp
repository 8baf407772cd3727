#pragma once
// Every distance estimator a run and a replay score, by name. Each reads one readout at a time,
// exactly as the Teensy on the module would, and never sees ground truth:
//   standard, prediction          the paper's (estimator/paper.hpp)
//   hold_last                     the baseline the paper leaves out (estimator/hold_last.hpp)
//   imu_prediction                the paper's future work (estimator/imu_prediction.hpp)
//   kalman                        flow, lidar and accelerometer fused (estimator/kalman.hpp)
//   external.<name>               the user's own: a program or a plug-in (estimator/external.hpp)

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimator/external.hpp"
#include "estimator/hold_last.hpp"
#include "estimator/imu_prediction.hpp"
#include "estimator/kalman.hpp"
#include "estimator/paper.hpp"
#include "estimator/sensor_log.hpp"

namespace tunnelsim::estimator {

struct EstimatorsOptions {
  MeasurementOptions standard;     ///< "standard": the paper's s = Σ θ·r
  PredictionOptions prediction;    ///< "prediction": the paper's prediction algorithm
  /// Also run "prediction_<other reading>": the prediction with the other velocity reading, so
  /// a table shows what the choice does.
  bool compare_velocity_readings = true;
  HoldLastOptions hold_last;            ///< "hold_last"
  ImuPredictionOptions imu_prediction;  ///< "imu_prediction"
  KalmanOptions kalman;                 ///< "kalman"
  /// Also run every estimator with its gyro compensation the other way, as "<name>_derotated"
  /// (compensated, where it is not) or "<name>_raw": both readings from one flight's log.
  bool compare_gyro_compensation = false;
  /// The user's own estimators by name, each a program or a plug-in; tabled after the built-ins.
  std::map<std::string, ExternalEstimatorOptions> external;
};

struct NamedEstimator {
  std::string name;
  std::unique_ptr<Estimator> estimator;
};

/// The built-in estimators' names, each the name of its options' section.
const std::vector<std::string>& estimatorNames();
/// Every name a run's tables may hold besides the externals': the built-ins and their variants.
std::vector<std::string> builtInTrackNames();
/// A fresh instance of one estimator by name, a built-in or one of `options.external` (whose
/// program starts now); null for a name it does not know.
std::unique_ptr<Estimator> makeEstimator(const std::string& name, const EstimatorsOptions& options);

/// The gyro-compensation switch of the estimator of that name (one of estimatorNames()).
bool& gyroCompensation(EstimatorsOptions& options, const std::string& name);

/// One fresh instance of each estimator the options name, in table order.
std::vector<NamedEstimator> makeEstimators(const EstimatorsOptions& options);

/// Distance over time, one value per readout.
struct DistanceTrack {
  std::vector<int64_t> t_us;
  std::vector<double> distance_m;
  std::vector<double> speed_mps, variance_m2;  ///< where an external estimator gives them, else empty
};

DistanceTrack runEstimator(Estimator& estimator, const SensorLog& log);
/// The same on a module of several sensors: `extra` their logs beside the module's own.
DistanceTrack runEstimator(Estimator& estimator, const SensorLog& log, const std::vector<SensorLog>& extra);

/// A module's several sensors as one log, for the estimators that read one flow: at each read
/// the row of the sensor whose quality is highest (the earlier sensor on a tie, the module's own
/// first), with the range its own rangefinder last returned (0: none yet) and the module's
/// accelerometer columns. Throws LogError unless every log has a row at each of the own log's reads.
SensorLog mergeByQuality(const SensorLog& own, const std::vector<SensorLog>& extra);

/// Every estimator of `options` over the whole log, fused with `extra` sensors' logs (the
/// Kalman filter measures each sensor; the others read mergeByQuality's log).
std::map<std::string, DistanceTrack> runEstimators(const EstimatorsOptions& options, const SensorLog& log,
                                                   const std::vector<SensorLog>& extra = {});

}  // namespace tunnelsim::estimator
