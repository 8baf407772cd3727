# What the LEDs' mount does (tunnelsim design configs/design_dtss_whatif_leds.yaml --out DIR).
# configs/design_dtss_whatif.yaml's recommendation faces the wall with every
# frame passing, yet reads short: the lights travel with the camera, so what they paint (the
# LEDs' glint on the semi-glossy liner, the laser's dots) stands still in the image while the
# liner's faint texture moves. Here the LEDs sit 4 cm from the lens (as built), or on arms 15
# or 30 cm out, which puts their mirror glint outside the 5.5° view from 1.5 m; with the laser
# grid or without it; BFLOW_F_THLD 40 or 10. The wall's conditions and the same unknowns as the
# what-if, four samples of them; screened at 4 m, the best three confirmed at 12 m.
batch: design_dtss_conditions.yaml
choices:
  facing:
    wall: {trajectory.facing: left_wall, module.leds.flux_lm: 1200}
  led_mount:
    at_4cm: {}
    arms_15cm: {module.leds.offsets_m: [[0, 0.15, 0], [0, -0.15, 0]]}
    arms_30cm: {module.leds.offsets_m: [[0, 0.30, 0], [0, -0.30, 0]]}
  lights:
    leds_and_laser: {module.lighting: leds_and_structured_light}
    leds: {module.lighting: leds}
  flow:
    px4flow_f_thld_40: {}
    px4flow_f_thld_10: {module.flow.px4flow.feature_threshold: 10}
unknowns:
  scene.materials.hdpe_liner.contrast: {min: 0.02, max: 0.08}
  scene.materials.used_water.flow_mps: [0.3, 0.6, 1.0]
unknown_samples: 4
unknown_seed: 1
constraints: {max_power_w: 25, max_mass_g: 150}
objective: {percentile: 90}
fidelity: {screen_distance_m: 4.0, confirm_distance_m: 12.0, confirm_best: 3}
calibration_error_pct: 5.1
