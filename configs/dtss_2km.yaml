# A whole flight, shaft to shaft down the DTSS trunk sewer: 2 km at 1 m/s, about a quadrotor's
# endurance, facing the wall from 1.5 m, LEDs at 1200 lm. Three modules: the paper's (the
# PX4Flow behind its 16 mm lens, LEDs 4 cm from the lens and the laser grid), the same with the
# firmware's feature threshold BFLOW_F_THLD at 10 instead of 40 (configs/design_dtss_whatif.yaml),
# and configs/design_dtss.yaml's recommendation (F_THLD 10, the LEDs on arms 30 cm out, no
# laser). Every estimator; tools/plot_run on a run draws each one's error along the flight.
base: dtss_flight.yaml
overrides:
  scene.tunnel.length_m: 2020.0
  trajectory.distance_m: 2000.0
  trajectory.facing: left_wall
  module.leds.flux_lm: 1200
matrix:
  - name: module
    key: [module.flow.px4flow.feature_threshold, module.lighting, module.leds.offsets_m]
    values:
      f_thld_40: [40, leds_and_structured_light, [[0, 0.04, 0], [0, -0.04, 0]]]
      f_thld_10: [10, leds_and_structured_light, [[0, 0.04, 0], [0, -0.04, 0]]]
      f_thld_10_arms_30cm: [10, leds, [[0, 0.30, 0], [0, -0.30, 0]]]
  - name: seed
    key: seed
    values: [1]
table: {rows: module, columns: seed, value: error_m}
report: {algorithm: []}
