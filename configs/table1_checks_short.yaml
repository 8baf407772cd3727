# CI's hold on the calibration (tunnelsim check configs/table1_checks_short.yaml): the 12 field
# conditions on 6 m each (configs/table1_short.yaml, ~2 min on two cores), every standard cell
# within the field's ±2.5 m and in the field's order. The full 50 m, three-seed version is
# configs/table1_checks.yaml.
batch: table1_short.yaml
checks:
  - name: table1_standard
    metric: reference_error_m
    per_cell: true
    estimator: standard
    min: -2.5
    max: 2.5
  - name: table1_order
    metric: reference_order
    estimator: standard
    ordering_margin_m: 2.5
    max: 0
