# Fit of the passenger tunnel's physical parameters to the field's Table 1 (standard rows):
#   tools/tunnelsim fit configs/table1_fit.yaml --out out/table1_fit
#   tools/tunnelsim fit configs/table1_fit.yaml --out out/table1_fit --scan KEY   (a 1-D sweep)
# On configs/table1_short.yaml: 6 m (one lamp period) per cell instead of 50 m, compared as
# fractions of their own truth scaled to the field's 50 m; the full 50 m batch
# (configs/table1.yaml, three seeds) checks the result. The starts come from 1-D scans
# (docs/calibration.md), where each parameter's physical reason is written down.
batch: table1_short.yaml
tolerance_m: 2.5
ordering_margin_m: 2.5
iterations: 2
parameters:
  - key: scene.lamps.intensity_w_sr               # the venue's ceiling lamps
    start: 0.72
    min: 0.1
    max: 10.0
    step: 1.15
    log: true
  - key: trajectory.standoff_by_facing_m.floor    # how high the carrier held the module
    start: 1.40
    min: 0.5
    max: 1.45
    step: 0.05
    affects: {surface: [floor]}
  - key: trajectory.standoff_by_facing_m.ceiling
    start: 1.23
    min: 0.5
    max: 1.45
    step: 0.025
    affects: {surface: [ceiling]}
  - key: scene.materials.white_ceiling.relief_m   # roughness of the painted render
    start: 0.000318
    min: 0.00005
    max: 0.005
    step: 1.15
    log: true
    affects: {surface: [ceiling]}
  - key: scene.materials.white_tiles.roughness    # glaze microfacet roughness
    start: 0.0580637
    min: 0.01
    max: 0.5
    step: 1.5
    log: true
    affects: {surface: [side_wall]}
  - key: module.structured_light.power_mw         # the laser diode's own power (the camera's share: filter, QE)
    start: 7.0
    min: 0.5
    max: 100.0
    step: 1.5
    log: true
    affects: {lighting: [structured_light, leds_and_structured_light]}
  - key: module.structured_light.pitch_deg        # which diffractive element: dot spacing
    start: 1.0
    min: 0.2
    max: 5.0
    step: 1.3
    log: true
    affects: {lighting: [structured_light, leds_and_structured_light]}
  - key: scene.materials.textured_concrete.worn_fraction   # floor worn smooth by foot traffic
    start: 0.12
    min: 0.0
    max: 0.6
    step: 0.03
    affects: {surface: [floor]}
  - key: scene.materials.textured_concrete.contrast        # the concrete's own texture
    start: 0.42
    min: 0.1
    max: 1.0
    step: 1.05
    log: true
    affects: {surface: [floor]}
  - key: trajectory.speed_mps                     # the carrier's walking pace
    start: 0.445256
    min: 0.3
    max: 1.0
    step: 0.05
  - key: module.camera.focus_m                    # where the carrier focused the M12 lens by hand
    start: 1.35
    min: 1.0
    max: 2.0
    step: 0.05
