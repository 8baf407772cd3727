# configs/quick.yaml: a small batch for first contact and CI (seconds on two cores): the
# concrete floor 1 m below, 1.5 m at 0.5 m/s, with and without the LEDs, two seeds.
base: floor_leds.yaml
overrides:
  trajectory.distance_m: 1.5
matrix:
  - name: lighting
    key: module.lighting
    values: [leds, no_leds]
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: lighting, columns: seed}
