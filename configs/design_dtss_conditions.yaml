# The conditions the sewer's design searches (configs/design_dtss*.yaml) fly each design in:
# configs/dtss_flight.yaml's sewer from 1 and 2 m at 0.5 and 1.5 m/s, two seeds (8 flights).
# The surface the sensor faces is a design's choice, not a condition; the water's speed is one
# of the unknowns.
base: dtss_flight.yaml
matrix:
  - name: height
    key: trajectory.standoff_m
    values: {1.0m: 1.0, 2.0m: 2.0}
  - name: speed
    key: trajectory.speed_mps
    values: {0.5mps: 0.5, 1.5mps: 1.5}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: height, columns: speed, value: error_m}
