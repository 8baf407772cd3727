# A deep-tunnel sewer (Singapore DTSS class): a circular concrete pipe of 6 m diameter in total
# darkness, the invert under a film of dark water.
tunnel:
  shape: circular
  width_m: 6.0
  height_m: 6.0
  length_m: 60.0
  arch_segments: 36
surfaces:
  floor: wet_invert
  walls: sewer_concrete
  ceiling: sewer_concrete
materials:
  sewer_concrete:
    albedo: 0.18
    contrast: 0.30
    grain_m: 0.002
    octaves: 7
    relief_m: 0.0008
    relief_scale_m: 0.006
    specular: 0.02
    roughness: 0.5
  wet_invert:
    albedo: 0.12
    contrast: 0.25
    grain_m: 0.002
    octaves: 6
    relief_m: 0.0005
    relief_scale_m: 0.006
    wet_fraction: 0.8
    wet_scale_m: 0.4
    wet_darkening: 0.6
ambient_irradiance_w_m2: 0.0
