# The field result to compare with (copied from shared/calibration/table1_standard.yaml):
# distance (m) reported by the standard algorithm after moving the module 50 m along a poorly
# lit passenger tunnel. Source: the seed paper's Table 1, "Standard Optical Flow" rows.
ground_truth_m: 50.0
cells:
  side_wall:   # reflective white tiles, lacking features
    no_leds: 0.0
    leds: 0.0
    structured_light: 0.0
    leds_and_structured_light: 2.4467
  floor:       # concrete with some texture
    no_leds: 20.07
    leds: 46.48
    structured_light: 20.55
    leds_and_structured_light: 47.45
  ceiling:     # white, with some texture
    no_leds: 32.83
    leds: 13.03
    structured_light: 30.91
    leds_and_structured_light: 17.15
