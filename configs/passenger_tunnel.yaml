# The field test's venue (scenes/passenger_tunnel.yaml): 50 m at 0.5 m/s by a walking carrier,
# 1 m from the surface. Change trajectory.facing (floor, left_wall, ceiling) and
# module.lighting (no_leds, leds, structured_light, leds_and_structured_light) for the 12
# conditions of the field test.
seed: 1
scene: ../scenes/passenger_tunnel.yaml
trajectory:
  facing: floor
  standoff_m: 1.0
  standoff_by_facing_m: {floor: 1.40, ceiling: 1.23}
  start_x_m: 2.0
  distance_m: 50.0
  speed_mps: 0.445256
  surge_fraction: 0.15
  surge_frequency_hz: 1.8
  heave_amplitude_m: 0.005
  heave_frequency_hz: 1.8
  nod_amplitude_deg: 0.5
  nod_frequency_hz: 1.8
module:
  lighting: leds
  structured_light:
    power_mw: 7.0
    pitch_deg: 1.0
  camera:
    # Batch speed: one rendered sample per binned pixel, the static surfaces drawn from a
    # surface cache (their noise baked once as the view passes, each pixel the mean of its
    # footprint: docs/performance.md), motion blur in image space (the default).
    render_samples_per_binned_px: 1
    surface_cache: true
    # Where the carrier focused the 16 mm f/1.4 lens, by hand, on the surfaces walked (fitted:
    # docs/calibration.md): between the ceiling's 1.23 m and the floor's 1.40 m.
    focus_m: 1.35
    motion_blur_px_per_sample: 4
