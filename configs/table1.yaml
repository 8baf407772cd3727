# The field test: the passenger tunnel, 3 surfaces × 4 lighting presets, 50 m each, three
# seeds, both estimators, beside the field result of the standard algorithm (the table gives
# each cell's mean ± spread over the seeds). configs/table1_checks.yaml holds it to ±2.5 m.
base: passenger_tunnel.yaml
matrix:
  - name: surface
    key: trajectory.facing
    values: {floor: floor, side_wall: left_wall, ceiling: ceiling}
  - name: lighting
    key: module.lighting
    values: [no_leds, leds, structured_light, leds_and_structured_light]
  - name: seed
    key: seed
    values: [1, 2, 3]
table: {rows: surface, columns: lighting}
reference: {file: table1_reference.yaml, estimator: standard}
