# Options away from their defaults, flown by the flight test (tools/flight_test --config).
estimators:
  prediction: {history: 20, combine: median}
  hold_last: {quality_threshold: 80}
  imu_prediction: {bias_time_s: 5.0}
  kalman: {quality_threshold: 60, flow_noise_mps: 0.01, gate_sigma: 5.0, max_rejections: 20}
