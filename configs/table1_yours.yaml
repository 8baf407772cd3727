# The field test of configs/table1.yaml with your own estimator beside the built-ins: here the
# worked example examples/python/standard.py (the paper's standard over the pipe protocol), as
# `yours`. Point its command at your program (or `plugin:` at your library) and run
#   tunnelsim batch configs/table1_yours.yaml
# table.md then has a `yours` table beside `standard`'s, each cell against the field result.
# The command runs in this file's base scenario's folder (configs/); docs/external_estimators.md.
base: passenger_tunnel.yaml
overrides:
  estimators.external.yours: {command: [/usr/bin/python3, ../examples/python/standard.py]}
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
