# The conditions configs/design_quick.yaml flies each design in: configs/floor_leds.yaml's
# concrete floor from 0.8 and 1.2 m, 1.5 m at 0.5 m/s, two seeds.
base: floor_leds.yaml
overrides:
  trajectory.distance_m: 1.5
matrix:
  - name: height
    key: trajectory.standoff_m
    values: {0.8m: 0.8, 1.2m: 1.2}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: height, columns: seed}
