# The sewer of configs/dtss.yaml with a second flow sensor: the paper's module facing the
# invert (the water) or the crown alone, and the same module with a second PX4Flow, lidar and
# LEDs on the crown (module.extra_sensors), or on the crown beside one facing the wall. The
# Kalman filter measures both sensors; the other algorithms read the better one's row at each
# read (docs/module_design.md). Its report.md ranks the algorithms in each condition, with each
# module's power and mass.
base: dtss_flight.yaml
overrides: {trajectory.distance_m: 12.0}
variants:
  invert: {trajectory.facing: floor}
  crown: {trajectory.facing: ceiling}
  invert_and_crown:
    trajectory.facing: floor
    module.extra_sensors:
      crown: {facing: ceiling, camera: {render_samples_per_binned_px: 1, surface_cache: true, motion_blur_px_per_sample: 4}}
  wall_and_crown:
    trajectory.facing: left_wall
    module.extra_sensors:
      crown: {facing: ceiling, camera: {render_samples_per_binned_px: 1, surface_cache: true, motion_blur_px_per_sample: 4}}
matrix:
  - name: water
    key: scene.materials.used_water.flow_mps
    values: {water_0.3mps: 0.3, water_1.0mps: 1.0}
  - name: height
    key: trajectory.standoff_m
    values: {1.0m: 1.0, 2.0m: 2.0}
  - name: speed
    key: trajectory.speed_mps
    values: {0.5mps: 0.5, 1.5mps: 1.5}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: water, columns: height, value: error_m}
report: {algorithm: []}
