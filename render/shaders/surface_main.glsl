// The surface fragment shader, part 5 of 5: main(), as the surface cache's bake or as a frame
// under the module's lights, the lamps and the fog.

#if BAKE
// A surface cache's fine grid: ring column i, row j samples the surface at ((i + ½)·τ,
// v0 + (j + ½)·τ) from the anchor of the run of columns being baked (where the lattices are
// anchored), its noise band-limited as a render of twice the cache's pixel resolution would have it.
uniform vec4 u_bake;  // τ (m), v0 (m), the noise's footprint (m), -
void main() {
  vec2 uv = vec2(gl_FragCoord.x * u_bake.x, u_bake.y + gl_FragCoord.y * u_bake.x);
  float texture_strength = textureStrength(uv, u_bake.z);
  vec2 slope = vec2(0.0);
#if RELIEF
  slope = u_m1.x * texture_strength * reliefNoise(uv, u_bake.z);
#endif
  o_fields = vec4(textureReflectance(uv, u_bake.z, texture_strength), slope, dot(slope, slope));
}
#else
void main() {
  float footprint = max(length(dFdx(v_offset)), length(dFdy(v_offset)));
  vec3 n = normalize(v_normal);
  vec3 view = normalize(-v_offset);
  if (dot(n, view) < 0.0) n = -n;  // meshes may face either way
  vec3 t_u = normalize(v_tangent - dot(v_tangent, n) * n);
#if SHEAR  // the water slows towards the banks: two phases of its texture, cross-faded
  float xi = min(1.0, abs(v_y) / u_flow.z);
  float deviation = -u_flow.x * (1.0 - u_flow.y) * xi * xi;  // from the centre line's speed
  vec2 uv_a = v_surface + u_flow_shifts.xy - vec2(deviation * u_flow_phases.x, 0.0);
  vec2 uv_b = v_surface + u_flow_shifts.zw - vec2(deviation * u_flow_phases.y, 0.0);
  Surface a = surfaceAt(uv_a, n, t_u, footprint CACHED(texture(u_cache, uv_a * u_cache_map.xy + u_cache_map.zw)));
  Surface b = surfaceAt(uv_b, n, t_u, footprint CACHED(texture(u_cache_b, uv_b * u_cache_map_b.xy + u_cache_map_b.zw)));
  float wa = u_flow_phases.z, wb = u_flow_phases.w;
  Surface s;
  // Two independent textures blended keep their contrast only if rescaled: σ·√(wa² + wb²).
  s.rho = clamp(u_m0.x + (wa * (a.rho - u_m0.x) + wb * (b.rho - u_m0.x)) / sqrt(wa * wa + wb * wb), 0.0, 1.0);
  s.f0 = wa * a.f0 + wb * b.f0;
  s.alpha = wa * a.alpha + wb * b.alpha;
  s.n = normalize(wa * a.n + wb * b.n);
  s.slope_var = 0.0;
#else
  // A cached surface that moves as one (or not at all) is where the vertices put it: v_cache.
  Surface s = surfaceAt(v_surface, n, t_u, footprint CACHED(texture(u_cache, v_cache)));
#endif
#if FOG  // Beer–Lambert: every light dims over its path to the surface, and then over the view's
  float view_loss = exp(-u_fog * length(v_camera));
#define PATH_LOSS(d2) exp(-u_fog * sqrt(d2))
#else
#define PATH_LOSS(d2) 1.0
#endif

  float radiance = s.rho / PI * u_ambient;
#if SPOTS > 0
  for (int i = 0; i < SPOTS; ++i) {
    vec3 to_light = v_spot[i].xyz;
    float d2 = dot(to_light, to_light);
    float inv = inversesqrt(d2);
    vec3 l = to_light * inv;
#if BEAM_COSINE  // bare dies: cos¹, no pow (two transcendentals a light a pixel)
    float beam = max(v_spot[i].w * inv, 0.0);
#else
    float beam = pow(max(v_spot[i].w * inv, 0.0), u_spot_beam[i].y);
#endif
    radiance += shade(s, view, l, u_spot_beam[i].x * beam / d2) * PATH_LOSS(d2);
  }
#endif
#if LAMPS
  for (int k = 0; k < LAMPS_NEAR; ++k) {
    vec3 to_light = v_lamp[k];
    float d2 = dot(to_light, to_light);
    radiance += shade(s, view, to_light * inversesqrt(d2), u_lamp_intensity / d2) * PATH_LOSS(d2);
  }
  // Lamps a spacing or more away: Σ E·cos = n · Σ E·l while every one is above the (tilted)
  // surface's horizon, and their glaze highlights are nowhere near a view that looks at the
  // surface square on.
  vec3 far = vec3(0.0);
#if LAMP_FIELD
  far = v_lamp_field;
#endif
  for (int k = 0; k < LAMPS_FAR; ++k) {
    vec3 to_light = u_far_lamp_pos[k] - v_offset;
    float inv = inversesqrt(dot(to_light, to_light));
    far += to_light * (inv * inv * inv);
  }
  radiance += s.rho / PI * u_lamp_intensity * max(dot(s.n, far), 0.0) * (1.0 - 0.5 * s.slope_var);
#endif
#if PROJECTOR >= 0
  o_laser_irradiance = 0.0;
  o_laser_response = 0.0;
  vec3 q = v_projector;
  if (q.z > 0.0) {
    vec2 t = q.xy / q.z;
    if (abs(t.x) <= u_sl_shape.z && abs(t.y) <= u_sl_shape.z) {
      vec3 to_light = u_sl_pos - v_offset;
      float d2 = dot(to_light, to_light);
      float sigma = u_sl_shape.y;
#if SURFACE_CACHE  // a pixel as wide as a dot: the dots' light averaged over it (σ² + side²/12), not sampled at its centre
      float side = footprint * inversesqrt(d2);
      sigma = sqrt(sigma * sigma + side * side / 12.0);
#endif
      float zero_order = u_sl_extra.x * ((u_sl_shape.y * u_sl_shape.y) / (sigma * sigma));
      float laser = u_sl_shape.w * projectorPattern(t, sigma) + zero_order * exp(-dot(t, t) / (2.0 * sigma * sigma));
      float response = shade(s, view, to_light * inversesqrt(d2), 1.0);
#if LASER_SPECKLE  // coherent light on a rough surface: a grain fixed to the surface
      response *= max(0.0, 1.0 + u_sl_extra.z / NOISE_STD * valueNoise(vec2(u_lattice_frac[SPECKLE_FIELD], 0.0) + v_surface / u_sl_extra.y,
                                                               ivec2(u_lattice_cell[SPECKLE_FIELD], 0), SPECKLE_LAYER).x);
#endif
      o_laser_irradiance = laser / d2 * PATH_LOSS(d2);
#if FOG
      o_laser_irradiance *= view_loss;  // the laser's share of what reaches the camera
#endif
      o_laser_response = response;
      radiance += o_laser_irradiance * o_laser_response;
    }
  }
#endif
#if FOG
#if PROJECTOR >= 0
  radiance = (radiance - o_laser_irradiance * o_laser_response) * view_loss + o_laser_irradiance * o_laser_response;
#else
  radiance *= view_loss;
#endif
#endif
  o_radiance = radiance;
  o_depth = v_camera.z;
}
#endif
