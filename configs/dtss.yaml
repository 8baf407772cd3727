# What to take underground (issue: the real target): the DTSS flight of configs/dtss_flight.yaml
# over what the module faces (the water flowing slowly or fast, the HDPE wall, the crown) ×
# lighting × height (standoff from the faced surface) × speed, two seeds; every estimator with
# and without gyro compensation (both read from each flight's log). Its report.md ranks the
# algorithms in each condition and names the mechanism that dominates.
base: dtss_flight.yaml
overrides: {trajectory.distance_m: 12.0}
matrix:
  - name: facing
    key: [trajectory.facing, scene.materials.used_water.flow_mps]
    values: {water_0.3mps: [floor, 0.3], water_1.0mps: [floor, 1.0], wall: [left_wall, 1.0], crown: [ceiling, 1.0]}
  - name: lighting
    key: module.lighting
    values: [leds, leds_and_structured_light]
  - name: height
    key: trajectory.standoff_m
    values: {1.0m: 1.0, 2.0m: 2.0}
  - name: speed
    key: trajectory.speed_mps
    values: {0.5mps: 0.5, 1.5mps: 1.5}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: facing, columns: speed, value: error_m}   # each estimator's error (m) over lighting, height and seeds
report: {algorithm: []}
