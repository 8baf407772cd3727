# The design search for the deep sewer (tunnelsim design configs/design_dtss.yaml --out DIR):
# which surface the module faces, the flow sensor and its lens, the firmware's feature
# threshold, how the lights are mounted and the LEDs' flux, within a UAV's budget of 25 W and
# 150 g for the module. Each design flies configs/design_dtss_conditions.yaml over two samples
# of what nobody has measured: the liner's texture contrast and the water's speed. The
# objective is the 90th percentile of |error| in % of the distance flown, of the design's best
# algorithm. Screened at 4 m a flight, the best five confirmed at 12 m. docs/design_search.md
# shows what it finds and why.
batch: design_dtss_conditions.yaml
choices:
  facing:
    water: {trajectory.facing: floor}
    wall: {trajectory.facing: left_wall}
    crown: {trajectory.facing: ceiling}
  sensor:
    px4flow_16mm: {}
    px4flow_6mm_at_1.5m: {module.camera.focal_length_mm: 6.0, module.flow.px4flow.focal_length_mm: 6.0, module.camera.focus_m: 1.5}
    pmw3901: {module.flow.method: pmw3901}
  firmware:
    # BFLOW_F_THLD, the PX4Flow's feature threshold (a parameter set over MAVLink); the PMW3901
    # has no such setting, so its two options fly the same module.
    f_thld_40: {}
    f_thld_10: {module.flow.px4flow.feature_threshold: 10}
  lights:
    # The PX4Flow module's two LEDs 4 cm from the lens (as built), the same with the laser grid,
    # or the LEDs on arms 30 cm out, which puts their mirror glint on the liner out of view.
    leds_at_4cm: {module.lighting: leds}
    leds_at_4cm_and_laser: {module.lighting: leds_and_structured_light}
    leds_on_30cm_arms: {module.lighting: leds, module.leds.offsets_m: [[0, 0.30, 0], [0, -0.30, 0]]}
ranges:
  module.leds.flux_lm: {min: 300, max: 1500}
max_evaluations: 2
unknowns:
  scene.materials.hdpe_liner.contrast: {min: 0.02, max: 0.08}
  scene.materials.used_water.flow_mps: [0.3, 0.6, 1.0]
unknown_samples: 2
unknown_seed: 1
constraints: {max_power_w: 25, max_mass_g: 150}
objective: {percentile: 90}
fidelity: {screen_distance_m: 4.0, confirm_distance_m: 12.0, confirm_best: 5}
# The venue calibration's held-out RMS, 2.56 m of the field's 50 m (docs/calibration.md).
calibration_error_pct: 5.1
