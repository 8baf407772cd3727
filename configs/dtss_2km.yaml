# A whole flight, shaft to shaft down the DTSS trunk sewer: 2 km at 1 m/s, about a quadrotor's
# endurance, facing the wall from 1.5 m. Two modules: the one configs/design_dtss.yaml
# recommends (its best.yaml: the PX4Flow behind its 16 mm lens, LEDs and the laser grid, 1200 lm
# a LED) and the one configs/design_dtss_whatif.yaml recommends (the same with the firmware's
# feature threshold BFLOW_F_THLD at 10 instead of 40). Every estimator; plots/ draws each one's
# error as it grows along the flight.
base: dtss_flight.yaml
overrides:
  scene.tunnel.length_m: 2020.0
  trajectory.distance_m: 2000.0
  trajectory.facing: left_wall
  module.lighting: leds_and_structured_light
  module.leds.flux_lm: 1200
matrix:
  - name: module
    key: module.flow.px4flow.feature_threshold
    values: {f_thld_40: 40, f_thld_10: 10}
  - name: seed
    key: seed
    values: [1]
table: {rows: module, columns: seed, value: error_m}
report: {algorithm: []}
