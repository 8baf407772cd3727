# CI's hold on the calibration (tunnelsim check configs/table1_checks_short.yaml): the 12 field
# conditions on 6 m each (configs/table1_short.yaml, ~25 s on two cores), every standard cell
# within the field's ±2.5 m. The order of conditions is checked on the full table only
# (configs/table1_checks.yaml, also in .ci/run): on 6 m the one pair it asks for (ceiling LEDs
# below LEDs + structured light, 13.0 vs 17.2 m in the field) reads 15.39 vs 15.29 m, and on 50 m
# 14.93 vs 15.00 (the laser adds next to nothing beside the LEDs: docs/calibration.md).
# The full 50 m, three-seed version is configs/table1_checks.yaml.
batch: table1_short.yaml
checks:
  - {name: side_wall, where: {surface: side_wall}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: ceiling, where: {surface: ceiling}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: floor, where: {surface: floor}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
