# The module 1 m above a textured concrete floor, LEDs on, 50 m at 0.5 m/s.
seed: 1
scene: ../scenes/concrete_tunnel.yaml
trajectory:
  facing: floor
  standoff_m: 1.0
  start_x_m: 2.0
  distance_m: 50.0
  speed_mps: 0.5
  # Carried by a walking person (gait ~1.8 Hz): the speed surges, the hand bobs and nods.
  # This motion matters: with perfectly smooth motion every PX4Flow tile sees the same
  # 0.83 px shift and the firmware's half-pixel steps read it as 1.0 px (+20 %).
  surge_fraction: 0.15
  surge_frequency_hz: 1.8
  heave_amplitude_m: 0.005
  heave_frequency_hz: 1.8
  nod_amplitude_deg: 0.5
  nod_frequency_hz: 1.8
module:
  lighting: leds
