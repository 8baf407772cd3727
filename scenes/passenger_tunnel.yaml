# The field-test venue: a poorly lit pedestrian tunnel. Floor of textured concrete, side
# walls of reflective white tiles, a white painted ceiling with some texture, dim lamps on the
# ceiling every few metres. Values and their reasons: docs/calibration.md.
tunnel:
  shape: rectangular
  width_m: 4.0
  height_m: 3.0
  length_m: 60.0
surfaces:
  floor: textured_concrete
  walls: white_tiles
  ceiling: white_ceiling
materials:
  textured_concrete:
    albedo: 0.30
    contrast: 0.42
    grain_m: 0.0015
    octaves: 7
    relief_m: 0.0003
    relief_scale_m: 0.004
    specular: 0.02
    roughness: 0.6
    worn_fraction: 0.12
    worn_scale_m: 0.3
    worn_texture: 0.0
  white_tiles:
    albedo: 0.80
    contrast: 0.02165
    grain_m: 0.002
    octaves: 5
    specular: 0.05
    roughness: 0.0580637
    tile_size_m: 0.15
    grout_width_m: 0.003
    grout_albedo: 0.45
  white_ceiling:
    albedo: 0.80
    contrast: 0.00433
    grain_m: 0.002
    octaves: 6
    relief_m: 0.000318
    relief_scale_m: 0.005
    specular: 0.01
    roughness: 0.5
lamps:
  spacing_m: 6.0
  first_x_m: 1.0
  y_m: 0.0
  z_m: 2.85
  intensity_w_sr: 0.72
ambient_irradiance_w_m2: 0.005
