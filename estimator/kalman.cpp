#include "estimator/kalman.hpp"

#include <algorithm>
#include <cmath>

namespace tunnelsim::estimator {

KalmanEstimator::KalmanEstimator(KalmanOptions options) : options_(options) {
  for (Measurement& m : measure_) m = Measurement(options.measurement);
  P_[1][1] = options.initial_speed_sigma_mps * options.initial_speed_sigma_mps;
  P_[2][2] = options.initial_bias_sigma_mps2 * options.initial_bias_sigma_mps2;
}

void KalmanEstimator::predict(Real dt_s, Real accel, bool has_accel) {
  const Real t = dt_s, k = has_accel ? Real(1) : Real(0);
  const Real F[3][3] = {{0, t, -Real(0.5) * t * t * k}, {0, 1, -t * k}, {0, 0, 1}};
  const Real u = k * (accel - x_[2]);
  const Real x[3] = {x_[1] * t + Real(0.5) * u * t * t, x_[1] + u * t, x_[2]};
  Real FP[3][3] = {}, next[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int m = 0; m < 3; ++m) FP[i][j] += F[i][m] * P_[m][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int m = 0; m < 3; ++m) next[i][j] += FP[i][m] * F[j][m];
  const Real noise = has_accel ? options_.accel_noise_mps2_rt_hz : options_.motion_noise_mps2_rt_hz;
  const Real q = noise * noise;
  next[0][0] += q * t * t * t / 3;
  next[0][1] += q * t * t / 2;
  next[1][0] += q * t * t / 2;
  next[1][1] += q * t;
  if (has_accel) next[2][2] += options_.bias_walk_mps2_rt_s * options_.bias_walk_mps2_rt_s * t;
  std::copy(x, x + 3, x_);
  std::copy(&next[0][0], &next[0][0] + 9, &P_[0][0]);
}

bool KalmanEstimator::correct(Real z_m, Real share, Real r_m2) {
  const Real innovation = z_m - share * x_[0];
  const Real S = share * share * P_[0][0] + r_m2;
  if (innovation * innovation > options_.gate_sigma * options_.gate_sigma * S) return false;
  Real K[3];
  for (int i = 0; i < 3; ++i) K[i] = share * P_[i][0] / S;
  for (int i = 0; i < 3; ++i) x_[i] += K[i] * innovation;
  Real next[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) next[i][j] = P_[i][j] - K[i] * share * P_[0][j];
  std::copy(&next[0][0], &next[0][0] + 9, &P_[0][0]);
  return true;
}

void KalmanEstimator::anchor(Real z_m, Real share, Real r_m2, Real dt_s, Real end_speed_offset) {
  x_[0] = z_m / share;
  x_[1] = x_[0] / dt_s + end_speed_offset;
  for (int i = 0; i < 3; ++i) P_[0][i] = P_[i][0] = P_[1][i] = P_[i][1] = 0.0;
  P_[0][0] = r_m2 / (share * share);
  P_[1][1] = P_[0][0] / (dt_s * dt_s);
  anchored_ = true;
  rejections_ = 0;
}

Real KalmanEstimator::updateSensors(const Readout* rows, int n) {
  n = std::min(n, kMaxFlowSensors);
  const Readout& r = rows[0];  // the module's own: its time and its accelerometer
  const Real dt_s = interval_.next_us(r) * Real(1e-6);
  struct Reading {
    Real z_m = 0, share = 0, R = 0;
    bool measured = false;
  } reading[kMaxFlowSensors];
  int best = -1;  // the measured reading of the highest quality
  for (int i = 0; i < n; ++i) {
    Reading& m = reading[i];
    const Real range_m = measure_[i].updateRange(rows[i]);
    m.z_m = measure_[i].angleRad(rows[i]) * range_m;
    m.measured = dt_s > 0 && range_m > 0 && goodFlow(rows[i], options_.quality_threshold);
    if (!m.measured) continue;
    m.share = std::min(Real(1), rows[i].integration_timespan_us * Real(1e-6) / dt_s);
    const Real flow_sigma = dt_s * options_.flow_noise_mps * Real(255) / rows[i].quality;
    const Real range_sigma = m.z_m * options_.range_noise_m / range_m;
    m.R = flow_sigma * flow_sigma * m.share + range_sigma * range_sigma;
    if (best < 0 || rows[i].quality > rows[best].quality) best = i;
  }
  if (!anchored_ && best < 0) {
    distance_m_ += reading[0].z_m;  // nothing to predict from yet: take what the sensor says
    return distance_m_;
  }
  const bool has_accel = r.imu_samples > 0;
  const Real accel = meanForwardAccel_mps2(r, dt_s);
  // The interval's mean speed lags its end speed by half the interval's change of speed.
  const Real end_speed_offset = has_accel ? Real(0.5) * (accel - x_[2]) * dt_s : Real(0);
  if (!anchored_) {
    anchor(reading[best].z_m, reading[best].share, reading[best].R, dt_s, end_speed_offset);
  } else {
    predict(dt_s, accel, has_accel);
    if (best >= 0) {
      bool accepted = false;
      for (int i = 0; i < n; ++i) {
        if (reading[i].measured && correct(reading[i].z_m, reading[i].share, reading[i].R)) accepted = true;
      }
      if (accepted) {
        rejections_ = 0;
      } else if (++rejections_ >= options_.max_rejections) {
        // disagreed too long to all be spikes
        anchor(reading[best].z_m, reading[best].share, reading[best].R, dt_s, end_speed_offset);
      }
    }
  }
  if (options_.clamp_negative) x_[0] = std::max(x_[0], Real(0)), x_[1] = std::max(x_[1], Real(0));
  distance_m_ += x_[0];
  return distance_m_;
}

}  // namespace tunnelsim::estimator
