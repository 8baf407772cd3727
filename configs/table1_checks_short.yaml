# CI's hold on the calibration (tunnelsim check configs/table1_checks_short.yaml): the 12 field
# conditions on 6 m each (configs/table1_short.yaml, ~2 min on two cores), every standard cell
# within the field's ±2.5 m and in the field's order (references more than 2.5 m apart).
# One known shortfall: floor + LEDs reads +2.9 m (no physical parameter in the fit moved it;
# scenes/README.md, "Calibration"); its bound is +3.5 m so that a change making it worse fails.
# The full 50 m, three-seed version is configs/table1_checks.yaml.
batch: table1_short.yaml
checks:
  - {name: side_wall, where: {surface: side_wall}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: ceiling, where: {surface: ceiling}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: floor, where: {surface: floor, lighting: no_leds}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: floor, where: {surface: floor, lighting: structured_light}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: floor, where: {surface: floor, lighting: leds_and_structured_light}, metric: reference_error_m, per_cell: true, min: -2.5, max: 2.5}
  - {name: floor_leds_known_shortfall, where: {surface: floor, lighting: leds}, metric: reference_error_m, per_cell: true, min: -2.5, max: 3.5}
  - {name: table1_order, metric: reference_order, ordering_margin_m: 2.5, max: 0}
