# A straight rectangular service tunnel of bare concrete, no lamps: the module's LED is the
# only light. Materials are procedural (see scenes/README.md for what each key means).
tunnel:
  shape: rectangular
  width_m: 4.0
  height_m: 3.0
  length_m: 60.0
surfaces:
  floor: concrete_floor
  walls: concrete_wall
  ceiling: concrete_ceiling
materials:
  concrete_floor:      # broom-finished concrete: grey, millimetre grain and aggregate
    albedo: 0.30
    contrast: 0.35
    grain_m: 0.0015
    octaves: 7
  concrete_wall:       # formwork concrete: smoother, lighter
    albedo: 0.40
    contrast: 0.20
    grain_m: 0.002
    octaves: 6
  concrete_ceiling:
    albedo: 0.45
    contrast: 0.15
    grain_m: 0.002
    octaves: 6
ambient_irradiance_w_m2: 0.0
