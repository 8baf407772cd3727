# The calibration against the field (tunnelsim check configs/table1_checks.yaml): the 12 field
# conditions over the full 50 m, three seeds (configs/table1.yaml, about 4 min on two cores);
# the mean of every standard cell within the field's ±2.5 m and in the field's order. CI runs
# the short version, configs/table1_checks_short.yaml.
batch: table1.yaml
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
