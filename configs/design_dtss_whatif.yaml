# Why the paper's module fails in the sewer, one part at a time (tunnelsim design
# configs/design_dtss_whatif.yaml --out DIR): the PX4Flow behind its 16 mm lens, LEDs 4 cm from
# the lens, with what bounds it changed. The surface it faces becomes the design's choice instead
# of a condition (the wall or the crown, never the moving water); the laser grid shines alone
# as well as beside the LEDs, whose light sets an exposure too short to show its dots; the
# firmware's feature threshold BFLOW_F_THLD, which rejects most of the liner's frames, is set
# from its 40 down to 10, 5 or 0 (a parameter of the shipped firmware, set over MAVLink), or the
# PX4Flow's camera is tracked by KLT instead. Flown over the same unknowns, four samples of
# them; screened at 4 m, the best three confirmed at 12 m.
batch: design_dtss_conditions.yaml
choices:
  facing:
    wall: {trajectory.facing: left_wall}
    crown: {trajectory.facing: ceiling}
  flow:
    px4flow_f_thld_40: {}
    px4flow_f_thld_10: {module.flow.px4flow.feature_threshold: 10}
    px4flow_f_thld_5: {module.flow.px4flow.feature_threshold: 5}
    px4flow_f_thld_0: {module.flow.px4flow.feature_threshold: 0}
    klt: {module.flow.method: klt}
  lights:
    leds_and_laser_1200lm: {module.lighting: leds_and_structured_light, module.leds.flux_lm: 1200}
    laser: {module.lighting: structured_light}
unknowns:
  scene.materials.hdpe_liner.contrast: {min: 0.02, max: 0.08}
  scene.materials.used_water.flow_mps: [0.3, 0.6, 1.0]
unknown_samples: 4
unknown_seed: 1
constraints: {max_power_w: 25, max_mass_g: 150}
objective: {percentile: 90}
fidelity: {screen_distance_m: 4.0, confirm_distance_m: 12.0, confirm_best: 3}
calibration_error_pct: 5.1
