# configs/minimal.yaml: the module 1 m above a concrete floor, its LEDs on, 5 m at 0.5 m/s.
scene: ../scenes/concrete_tunnel.yaml
trajectory: {facing: floor, standoff_m: 1.0, start_x_m: 2.0, distance_m: 5.0, speed_mps: 0.5,
             surge_fraction: 0.15, heave_amplitude_m: 0.005, nod_amplitude_deg: 0.5}
module: {lighting: leds}
