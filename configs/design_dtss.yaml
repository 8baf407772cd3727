# The design search for the deep sewer (tunnelsim design configs/design_dtss.yaml --out DIR):
# the flow sensor and its lens, the laser beside the LEDs, and the LEDs' flux, within a UAV's
# budget of 25 W and 150 g for the module; each design flown in configs/design_dtss_conditions.yaml
# over two samples of what nobody has measured: the liner's texture contrast and the water's
# speed. The objective is the 90th percentile of |error| in % of the distance flown, of the
# design's best algorithm. Screened at 4 m a flight, the best three confirmed at 12 m.
batch: design_dtss_conditions.yaml
choices:
  sensor:
    px4flow_16mm: {}
    px4flow_6mm_at_1.5m: {module.camera.focal_length_mm: 6.0, module.flow.px4flow.focal_length_mm: 6.0, module.camera.focus_m: 1.5}
    pmw3901: {module.flow.method: pmw3901}
  lights:
    leds: {module.lighting: leds}
    leds_and_laser: {module.lighting: leds_and_structured_light}
ranges:
  module.leds.flux_lm: {min: 300, max: 1500}
max_evaluations: 3
unknowns:
  scene.materials.hdpe_liner.contrast: {min: 0.02, max: 0.08}
  scene.materials.used_water.flow_mps: [0.3, 0.6, 1.0]
unknown_samples: 2
unknown_seed: 1
constraints: {max_power_w: 25, max_mass_g: 150}
objective: {percentile: 90}
fidelity: {screen_distance_m: 4.0, confirm_distance_m: 12.0, confirm_best: 3}
# The venue calibration's held-out RMS, 2.56 m of the field's 50 m (docs/calibration.md).
calibration_error_pct: 5.1
