# Fit of the passenger tunnel's physical parameters to the field's Table 1 (standard rows):
#   tools/tunnelsim fit configs/table1_fit.yaml --out out/table1_fit
# Runs are 6 m (one lamp period) instead of 50 m, compared as fractions of their own truth
# scaled to the field's 50 m; the full 50 m batch (configs/table1.yaml) checks the result.
# Each parameter's physical reason: scenes/README.md.
batch: table1.yaml
overrides: {trajectory.distance_m: 6.0}
only: {seed: ["1"]}
tolerance_m: 2.5
ordering_margin_m: 1.0
iterations: 3
parameters:
  - key: scene.lamps.intensity_w_sr           # the venue's ceiling lamps
    start: 1.0
    min: 0.1
    max: 10.0
    step: 1.5
    log: true
  - key: trajectory.standoff_by_facing_m.floor    # how the carrier held the module
    start: 1.2
    min: 0.5
    max: 1.45
    step: 0.1
    affects: {surface: [floor]}
  - key: trajectory.standoff_by_facing_m.ceiling
    start: 1.2
    min: 0.5
    max: 1.45
    step: 0.1
    affects: {surface: [ceiling]}
  - key: scene.materials.white_ceiling.contrast   # albedo texture of the paint
    start: 0.02
    min: 0.002
    max: 0.2
    step: 1.5
    log: true
    affects: {surface: [ceiling]}
  - key: scene.materials.white_ceiling.relief_m   # roughness of the painted render
    start: 0.0008
    min: 0.00005
    max: 0.005
    step: 1.5
    log: true
    affects: {surface: [ceiling]}
  - key: scene.materials.white_tiles.roughness    # glaze microfacet roughness
    start: 0.08
    min: 0.01
    max: 0.5
    step: 1.5
    log: true
    affects: {surface: [side_wall]}
  - key: scene.materials.white_tiles.grout_albedo
    start: 0.65
    min: 0.3
    max: 0.8
    step: 0.05
    affects: {surface: [side_wall]}
  - key: module.structured_light.power_mw         # laser pattern projector
    start: 2.0
    min: 0.2
    max: 50.0
    step: 1.5
    log: true
    affects: {lighting: [structured_light, leds_and_structured_light]}
