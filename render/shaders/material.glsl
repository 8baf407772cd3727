// The surface fragment shader, part 3 of 5: a material at a point of its surface (texture,
// tiles, wet, worn and foam patches, relief, weld seams), evaluated or fetched from a surface cache.

struct Surface {
  float rho;       // diffuse albedo
  float f0;        // specular reflectance at normal incidence
  float alpha;     // specular roughness
  vec3 n;          // shading normal
  float slope_var; // variance of the relief's slope within the pixel (a surface cache's; else 0)
};

// A reflectance `rho` of the material's texture moved to a patch of mean `albedo` (foam, a
// weld bead): its relative texture kept.
float withMeanAlbedo(float rho, float albedo) { return rho * albedo / max(u_m0.x, 1e-3); }

// What of the surface a surface cache bakes: the share of its texture left (worn patches), its
// reflectance with the texture, and the relief's noise gradient.
float textureStrength(vec2 uv, float footprint) {
#if WORN  // worn smooth in patches: the texture's contrast and relief mostly gone
  return mix(1.0, u_m4.z, patches(uv, u_m4.x, u_m4.y, footprint, WORN_LAYER, WORN_FIELD));
#else
  return 1.0;
#endif
}
float textureReflectance(vec2 uv, float footprint, float texture_strength) {
  float rho = u_m0.x;
#if TEXTURE_OCTAVES > 0
  rho *= 1.0 + texture_strength * u_m0.y * fbm(uv, u_m0.z, TEXTURE_OCTAVES, footprint, 0u, TEXTURE_FIELD).x;
#endif
  return rho;
}
vec2 reliefNoise(vec2 uv, float footprint) { return fbm(uv, u_m1.y, 3, max(footprint, 1e-6), 20u, RELIEF_FIELD).yz; }

#if SURFACE_CACHE
uniform sampler2D u_cache;   // per texel: box means of reflectance, slope (u, v) and slope²
in vec2 v_cache;             // where v_surface is in it (affine in the position: interpolated exactly)
#if SHEAR                    // water's second phase has a cache of its own; each phase's texture
uniform sampler2D u_cache_b; // coordinate is worked out per pixel, so are its caches'
uniform vec4 u_cache_map, u_cache_map_b;
#endif
// A cached surface gets its fields from the caller: the texels at uv.
#define CACHED(x) , x
#else
#define CACHED(x)
#endif

Surface surfaceAt(vec2 uv, vec3 n, vec3 t_u, float footprint CACHED(vec4 baked)) {
  Surface s;
  s.slope_var = 0.0;
#if SURFACE_CACHE
  s.rho = baked.x;
  float relief = 1.0;  // the baked slope has the relief's height in it
#else
  float texture_strength = textureStrength(uv, footprint);
  s.rho = textureReflectance(uv, footprint, texture_strength);
  float relief = u_m1.x * texture_strength;
#endif
  s.f0 = u_m1.z;
  s.alpha = max(u_m1.w, 0.01);
  s.n = n;
#if TILES  // matte grout lines between glazed faces
  vec2 cell = (uv + vec2(u_phase.x, 0.0)) / u_m2.x;
  vec2 edge = min(fract(cell), 1.0 - fract(cell)) * u_m2.x;  // distance to the nearest grout centre line
  float half_w = 0.5 * u_m2.y;
  float grout = 1.0 - smoothstep(half_w - footprint, half_w + footprint, min(edge.x, edge.y));
  s.rho = mix(s.rho, u_m2.z, grout);
  s.f0 = mix(s.f0, 0.0, grout);
#endif
#if WET  // water film in patches: darker, a near-perfect mirror, relief drowned
  float wet = patches(uv, u_m2.w, u_m3.x, footprint, WET_LAYER, WET_FIELD);
  s.rho *= 1.0 - u_m3.y * wet;
  s.f0 = mix(s.f0, 0.02, wet);
  s.alpha = mix(s.alpha, 0.02, wet);
  relief *= 1.0 - wet;
#endif
#if FOAM  // foam floating in patches: matte and bright (its bubbles keep the texture), the ripples under it hidden
  float foam = patches(uv, u_m5.x, u_m5.y, footprint, FOAM_LAYER, FOAM_FIELD);
  s.rho = mix(s.rho, withMeanAlbedo(s.rho, u_m5.z), foam);
  s.f0 = mix(s.f0, 0.0, foam);
  relief *= 1.0 - foam;
#endif
  vec2 slope = vec2(0.0);  // of the height field along (u, v)
#if SURFACE_CACHE
  slope += relief * baked.yz;
  s.slope_var = relief * relief * max(baked.w - dot(baked.yz, baked.yz), 0.0);
#elif RELIEF  // height field -> tilted normal, from the analytic gradient along the surface
  slope += relief * reliefNoise(uv, footprint);
#endif
#if SEAMS  // weld beads: h = H·cos(π·d/w) across a bead of width w, d from its centre line
  vec2 pitch = u_m6.xy, half_w = vec2(0.5 * u_m6.z);
  vec2 along = uv + vec2(u_phase.y, 0.0);
  vec2 d = along - pitch * floor(along / max(pitch, vec2(1e-9)) + 0.5);
  vec2 on = (1.0 - smoothstep(half_w - footprint, half_w + footprint, abs(d))) * step(1e-9, pitch);
  slope -= on * u_m6.w * PI / u_m6.z * sin(PI * clamp(d / u_m6.z, -0.5, 0.5));
  s.rho = mix(s.rho, withMeanAlbedo(s.rho, u_m7.x), max(on.x, on.y));
#endif
#if RELIEF || SEAMS || SURFACE_CACHE
  s.n = normalize(n - slope.x * t_u - slope.y * cross(n, t_u));
#endif
  s.rho = clamp(s.rho, 0.0, 1.0);
  return s;
}
