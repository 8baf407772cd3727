# Bounds CI holds the simulation to (tunnelsim check configs/ci_checks.yaml --junit FILE).
batch: quick.yaml
checks:
  - name: floor_leds_standard_within_5_percent
    where: {lighting: leds}
    estimator: standard
    metric: abs_error_pct
    max: 5.0
  - name: floor_leds_prediction_within_5_percent
    where: {lighting: leds}
    estimator: prediction
    metric: abs_error_pct
    max: 5.0
  - name: floor_leds_flow_is_valid
    where: {lighting: leds}
    metric: valid_readout_fraction
    min: 0.95
  - name: dark_floor_gives_no_flow
    where: {lighting: no_leds}
    metric: mean_quality
    max: 5.0
