# A deep-tunnel sewer (Singapore DTSS class; scenes/README.md has the sources): a circular pipe
# of 6 m internal diameter lined with HDPE, in total darkness, the used water flowing along
# its invert. The water's surface is what a downward camera sees: it moves.
tunnel:
  shape: circular
  width_m: 6.0
  height_m: 6.0
  length_m: 60.0
  arch_segments: 36
  water_depth_m: 0.6
surfaces:
  floor: hdpe_liner     # above the water line the invert is lined too
  walls: hdpe_liner
  ceiling: hdpe_liner
  water: used_water
  invert: concrete_invert  # under the water, out of the camera's sight; the lidar may reach it
materials:
  hdpe_liner:
    # Smooth extruded HDPE: little texture, semi-glossy (n ≈ 1.53, so F0 ≈ 0.044), soiled
    # in low-contrast patches of biofilm (wet_* as darker, glossier patches).
    albedo: 0.45
    contrast: 0.04
    grain_m: 0.003
    octaves: 6
    relief_m: 0.0001
    relief_scale_m: 0.01
    specular: 0.044
    roughness: 0.25
    wet_fraction: 0.25
    wet_scale_m: 0.3
    wet_darkening: 0.3
    # Sheets joined by extrusion welds: a rounded bead 3 cm wide and 3 mm high along every
    # edge, every 2.5 m along the pipe and every 3 m around it (sheet sizes assumed).
    seam_pitch_m: 2.5
    seam_pitch_around_m: 3.0
    seam_width_m: 0.03
    seam_height_m: 0.003
    seam_albedo: 0.5
  used_water:
    # Turbid used water: dark, its texture the suspended matter and foam it carries, ripples of
    # a few centimetres, water's Fresnel F0 of 0.02 on a smooth surface; all of it flowing.
    albedo: 0.08
    contrast: 0.35
    grain_m: 0.004
    octaves: 6
    relief_m: 0.0004
    relief_scale_m: 0.02
    specular: 0.02
    roughness: 0.08
    flow_mps: 1.0
    # On the centre line; slower towards the banks (0.6 of it at the water's edge, 1.8 m out),
    # its surface features renewed by the turbulence within about 2 s.
    flow_bank_share: 0.6
    flow_half_width_m: 1.8
    flow_renewal_s: 2.0
    # At the lidar's 905 nm water absorbs (a ≈ 6.8 /m): volume reflectance ≈ 0.33·b_b/a, with
    # b_b ≈ 0.06 /m of back-scatter for moderately turbid water, is about 0.003.
    lidar_reflectance: 0.003
    # The pulse goes in (n = 1.33) and loses a ≈ 6.8 /m to absorption plus ~3 /m to the
    # suspended solids' scattering: through 0.6 m and back, e^-12, so no echo from the invert.
    refractive_index: 1.33
    attenuation_per_m: 10.0
    # Foam from the drop shafts' turbulence and the detergents in used water, in patches
    # drifting with it: a few per cent of the surface, bright and matte.
    foam_fraction: 0.03
    foam_scale_m: 0.15
    foam_albedo: 0.6
    foam_lidar_reflectance: 0.5
  concrete_invert:
    # The unlined concrete invert under the used water (only its 905 nm reflectance matters:
    # wet concrete, darker than dry's ~0.35).
    albedo: 0.25
    contrast: 0.2
    lidar_reflectance: 0.25
ambient_irradiance_w_m2: 0.0
