# The module 1 m above a textured concrete floor, LED on, 50 m at 0.5 m/s.
seed: 1
scene: ../scenes/concrete_tunnel.yaml
trajectory:
  facing: floor
  standoff_m: 1.0
  start_x_m: 2.0
  distance_m: 50.0
  speed_mps: 0.5
module:
  led:
    enabled: true
    intensity_w_sr: 2.0
  camera:
    exposure_s: 0.002
    analog_gain: 1.5
