# The sewer of configs/dtss.yaml through three lenses on the PX4Flow: the 16 mm it ships with
# drawn in focus at every depth (a pinhole: dtss.yaml's module), the same lens focused by hand
# at 1.5 m (between the flights' 1 and 2 m), and a 6 mm lens focused at 1.5 m (its depth of
# field then runs from 0.6 m to infinity). The firmware's LENS_FOCAL_LEN follows the lens.
# Its report.md ranks the algorithms in each condition; the lens is one of its factors.
base: dtss_flight.yaml
overrides: {trajectory.distance_m: 12.0}
matrix:
  - name: lens
    key: [module.camera.focal_length_mm, module.flow.px4flow.focal_length_mm, module.camera.focus_m]
    values: {16mm_pinhole: [16.0, 16.0, 0.0], 16mm_at_1.5m: [16.0, 16.0, 1.5], 6mm_at_1.5m: [6.0, 6.0, 1.5]}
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
table: {rows: facing, columns: lens, value: error_m}
report: {algorithm: []}
