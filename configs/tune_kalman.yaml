# Tunes the Kalman filter on the stored runs of configs/table1_short.yaml (run that batch
# first: tools/tunnelsim batch configs/table1_short.yaml --out out/table1_short). Nothing is
# rendered: each setting re-runs the estimator on the 12 logs. Held out by surface: tuned on
# two surfaces, scored on the third.
runs: ../out/table1_short
estimator: kalman
parameters:
  - {key: quality_threshold, grid: [40, 70, 100, 130]}
  - {key: flow_noise_mps, min: 0.005, max: 0.5, log: true, grid: 3}
  - {key: accel_noise_mps2_rt_hz, min: 0.01, max: 3.0, log: true, grid: 3}
  - {key: gate_sigma, min: 1.5, max: 10, grid: 3}
objective: {value: error_pct, statistic: mean_abs}
folds: {by: surface}
search: {evaluations: 150}
