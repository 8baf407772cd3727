# A whole flight of the design configs/design_dtss.yaml recommends (its best.yaml: the PX4Flow
# behind its 16 mm lens, LEDs and the laser grid, 1200 lm a LED), shaft to shaft down the DTSS
# trunk sewer: 2 km at 1 m/s, about a quadrotor's endurance, facing in turn the water, the wall
# and the crown from 1.5 m. Every estimator; plots/ draws each one's error as it grows along
# the flight. About 3 minutes a flight on one core.
base: dtss_flight.yaml
overrides:
  scene.tunnel.length_m: 2020.0
  trajectory.distance_m: 2000.0
  module.lighting: leds_and_structured_light
  module.leds.flux_lm: 1200
matrix:
  - name: facing
    key: trajectory.facing
    values: {water: floor, wall: left_wall, crown: ceiling}
  - name: seed
    key: seed
    values: [1]
table: {rows: facing, columns: seed, value: error_m}
report: {algorithm: []}
