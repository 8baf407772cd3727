# The conditions configs/design_dtss.yaml flies each design in: the sewer of configs/dtss.yaml,
# its water, wall and crown from 1 and 2 m at 0.5 and 1.5 m/s, two seeds (24 flights). The
# water's speed is one of the design file's unknowns, not a condition here.
base: dtss_flight.yaml
matrix:
  - name: facing
    key: trajectory.facing
    values: {water: floor, wall: left_wall, crown: ceiling}
  - name: height
    key: trajectory.standoff_m
    values: {1.0m: 1.0, 2.0m: 2.0}
  - name: speed
    key: trajectory.speed_mps
    values: {0.5mps: 0.5, 1.5mps: 1.5}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: facing, columns: height, value: error_m}
