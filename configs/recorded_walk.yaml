# configs/recorded_walk.yaml: a logged path flown again. The walk configs/minimal.yaml makes, as
# `run --ulog` logs it (examples/logs/minimal_walk.ulg), now in the passenger tunnel.
scene: ../scenes/passenger_tunnel.yaml
trajectory: {carrier: recorded, log: ../examples/logs/minimal_walk.ulg, facing: floor, standoff_m: 1.0, start_x_m: 2.0}
module: {lighting: leds}
