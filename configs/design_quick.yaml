# configs/design_quick.yaml: the design search's machinery in about a minute on two cores: the
# PX4Flow or a PMW3901, the LEDs' flux between 300 and 1500 lm, flown in
# configs/design_quick_conditions.yaml over two samples of the concrete's texture contrast;
# screened at 0.5 m, the best two confirmed at 1.5 m. configs/design_dtss.yaml is the sewer's
# real search.
batch: design_quick_conditions.yaml
choices:
  sensor:
    px4flow: {}
    pmw3901: {module.flow.method: pmw3901}
ranges:
  module.leds.flux_lm: {min: 300, max: 1500}
max_evaluations: 2
unknowns:
  scene.materials.concrete_floor.contrast: {min: 0.1, max: 0.4}
unknown_samples: 2
constraints: {max_power_w: 25, max_mass_g: 150}
objective: {percentile: 90}
fidelity: {screen_distance_m: 0.5, confirm_distance_m: 1.5, confirm_best: 2}
