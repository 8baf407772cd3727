# The sewer of configs/dtss.yaml with two flow sensors in turn: the paper's PX4Flow behind its
# 16 mm lens, and a PMW3901 in its place (its own 42° lens, module.flow.method: pmw3901). The
# rest of the module, the lights and the flights are the same. Its report.md ranks the
# algorithms in each condition; the sensor is one of its factors.
base: dtss_flight.yaml
overrides: {trajectory.distance_m: 12.0}
matrix:
  - name: sensor
    key: module.flow.method
    values: [px4flow, pmw3901]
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
table: {rows: facing, columns: sensor, value: error_m}
report: {algorithm: []}
