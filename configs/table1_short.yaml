# The field test of configs/table1.yaml in short: 6 m (one lamp period) per cell, seed 1, each
# distance scaled to the field's 50 m (× 50 / its own truth). The condition the fit
# (configs/table1_fit.yaml) was made on; configs/table1_checks_short.yaml runs it in CI.
base: passenger_tunnel.yaml
overrides: {trajectory.distance_m: 6.0}
matrix:
  - name: surface
    key: trajectory.facing
    values: {floor: floor, side_wall: left_wall, ceiling: ceiling}
  - name: lighting
    key: module.lighting
    values: [no_leds, leds, structured_light, leds_and_structured_light]
  - name: seed
    key: seed
    values: [1]
table: {rows: surface, columns: lighting}
reference: {file: table1_reference.yaml, estimator: standard}
