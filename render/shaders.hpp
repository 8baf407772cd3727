#pragma once
// GLSL 3.30 core sources of the tunnel renderer. The fragment shader is specialised per
// material and lighting (see shaderDefines in renderer.cpp): llvmpipe runs every branch of an
// uber-shader with masked lanes, so a feature that is off must not be in the program at all.

namespace tunnelsim::render::shaders {

// Expects CHUNK_M, SPOTS and LAMPS_NEAR before it. Positions arrive as a chunk index along x (an exact integer) and
// an offset within the chunk, and leave relative to the camera: a float is then as fine 40 km
// down the sewer as at its start.
inline constexpr const char* kVertex = R"(
layout(location = 0) in vec3 a_position;  // x within its chunk, y, z
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_surface;   // u within its chunk, v
layout(location = 3) in vec3 a_tangent;
layout(location = 4) in ivec2 a_chunk;    // the chunks of x and of u
uniform int u_camera_chunk;
uniform vec3 u_camera_local;    // the camera: x within its chunk, y, z
uniform mat3 u_R_camera_world;
uniform vec4 u_intrinsics;      // fx, fy, cx, cy
uniform vec2 u_size;
uniform vec2 u_near_far;
// What is affine in the position is worked out here: interpolated, it is exact at every pixel,
// and it costs the fragment shader nothing.
uniform vec3 u_lamp_field_w;  // the far lamps' diffuse light as a linear field (render/lamp_field.hpp)
uniform mat3 u_lamp_field_j;
uniform vec4 u_cache_map;     // a surface cache's texture coordinates: v_surface·xy + zw
uniform mat3 u_sl_R;          // world -> projector
uniform vec3 u_sl_pos;
#if SPOTS > 0
uniform vec3 u_spot_pos[4];
uniform vec3 u_spot_axis[4];
out vec4 v_spot[SPOTS];        // to each spot, and how far the point lies along its beam's axis
#endif
#if LAMPS_NEAR > 0
uniform vec3 u_lamp_pos[9];    // the nearest LAMPS_NEAR, shaded in full
out vec3 v_lamp[LAMPS_NEAR];   // to each of them
#endif
out vec3 v_offset;   // from the camera, along the world's axes
out vec3 v_normal;
out vec3 v_camera;
out vec2 v_surface;  // from the camera's x along u, and v
out vec3 v_tangent;
out float v_y;       // across the tunnel (world y: small, exact)
out vec3 v_lamp_field;
out vec2 v_cache;
out vec3 v_projector;  // the point in the projector's frame
void main() {
  v_y = a_position.y;
  v_offset = a_position - u_camera_local;
  v_offset.x += float(a_chunk.x - u_camera_chunk) * CHUNK_M;
  vec3 pc = u_R_camera_world * v_offset;
  v_lamp_field = u_lamp_field_w + u_lamp_field_j * v_offset;
  v_normal = a_normal;
  v_camera = pc;
  v_surface = vec2(a_surface.x - u_camera_local.x + float(a_chunk.y - u_camera_chunk) * CHUNK_M, a_surface.y);
  v_tangent = a_tangent;
  v_cache = v_surface * u_cache_map.xy + u_cache_map.zw;
  v_projector = u_sl_R * (v_offset - u_sl_pos);
#if SPOTS > 0
  for (int i = 0; i < SPOTS; ++i) {
    vec3 to_light = u_spot_pos[i] - v_offset;
    v_spot[i] = vec4(to_light, -dot(to_light, u_spot_axis[i]));
  }
#endif
#if LAMPS_NEAR > 0
  for (int k = 0; k < LAMPS_NEAR; ++k) v_lamp[k] = u_lamp_pos[k] - v_offset;
#endif
  float n = u_near_far.x, f = u_near_far.y;
  // Image y (down) maps to window y, so glReadPixels' first row is the image's top row.
  gl_Position = vec4(2.0 * u_intrinsics.x / u_size.x * pc.x + (2.0 * u_intrinsics.z / u_size.x - 1.0) * pc.z,
                     2.0 * u_intrinsics.y / u_size.y * pc.y + (2.0 * u_intrinsics.w / u_size.y - 1.0) * pc.z,
                     (f + n) / (f - n) * pc.z - 2.0 * f * n / (f - n),
                     pc.z);
}
)";

// Expects the defines TEXTURE_OCTAVES, RELIEF, TILES, SEAMS, WET, WORN, FOAM, SHEAR, SPECULAR, WET_LAYER, WORN_LAYER, FOAM_LAYER, SPOTS (BEAM_COSINE), LAMPS (with
// LAMPS_NEAR, LAMPS_FAR, LAMP_FIELD), PROJECTOR (-1 off, else the pattern), LASER_SPECKLE, SPECKLE_LAYER,
// FOG, and the noise fields' indices (see NoiseField in renderer.cpp) before it. Loop counts
// are defines too: llvmpipe unrolls a constant loop and runs a uniform-bounded one lane-masked.
// Lights and surface points are relative to the camera (v_offset); a noise field's lattice is
// placed by where the view's origin falls on its finest octave (u_lattice_cell, u_lattice_frac,
// along u), worked out in double precision on the CPU.
inline constexpr const char* kFragment = R"(
const float PI = 3.14159265358979;
// Std of one octave of the 2-D value noise below (lattice uniform in [-1, 1], quintic fade):
// sqrt(E[w²]² / 3) with E[w²] = ∫(1-u)² + u² df = 0.78355.
const float NOISE_STD = 0.45238;
// (albedo, contrast, grain, octaves), (relief, relief scale, specular, roughness),
// (tile size, grout width, grout albedo, wet threshold), (wet scale, wet darkening, -, -),
// (worn threshold, worn scale, worn texture, -), (foam threshold, foam scale, foam albedo, -),
// (seam pitch along u, along v, bead width, bead height), (seam albedo, -, -, -).
uniform vec4 u_m0, u_m1, u_m2, u_m3, u_m4, u_m5, u_m6, u_m7;
uniform vec2 u_spot_beam[4];   // intensity W/sr, cos exponent
uniform vec3 u_far_lamp_pos[9];  // LAMPS_FAR more: diffuse only, summed as one irradiance vector
uniform float u_lamp_intensity;  // W/sr, isotropic
uniform float u_ambient;
uniform vec3 u_sl_pos;           // the projector
uniform vec4 u_sl_shape;         // pitch, sigma, tan(half fov), peak intensity
uniform vec4 u_sl_extra;         // zero-order peak intensity, speckle cell, speckle contrast, -
uniform float u_fog;             // extinction per metre of air
uniform int u_lattice_cell[NOISE_FIELDS];    // the finest lattice's cell the view's origin is in
uniform float u_lattice_frac[NOISE_FIELDS];  // and where in it
uniform vec2 u_phase;            // the view's origin within its tile and within its sheet (m, along u)
uniform vec4 u_flow;             // centre-line speed, bank share, half width (render/water.hpp)
uniform vec4 u_flow_phases;      // the two phases' ages (s) and weights
uniform vec4 u_flow_shifts;      // the two phases' lattice patches (u, v each)
in vec3 v_offset;
in vec3 v_lamp_field;  // the lamps beyond the far ones as a linear field of it (LAMP_FIELD)
in vec3 v_projector;   // the point in the projector's frame (PROJECTOR)
#if SPOTS > 0
in vec4 v_spot[SPOTS];       // to each spot, and the point's distance along its axis
#endif
#if LAMPS_NEAR > 0
in vec3 v_lamp[LAMPS_NEAR];  // to each of the nearest lamps, shaded in full
#endif
in vec3 v_normal;
in vec3 v_camera;
in vec2 v_surface;
in vec3 v_tangent;
in float v_y;
#if BAKE
layout(location = 0) out vec4 o_fields;
#else
layout(location = 0) out float o_radiance;
layout(location = 1) out float o_depth;
#if PROJECTOR >= 0
layout(location = 2) out float o_laser_irradiance;  // moves with the module
layout(location = 3) out float o_laser_response;    // moves with the surface
#endif
#endif

uint hash(uvec3 q) {
  uint h = q.x * 0x8da6b343u ^ q.y * 0xd8163841u ^ q.z * 0xcb1ab31fu;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return h;
}
float unit(uint h) { return float(h) * (1.0 / 4294967295.0); }
float lattice(ivec2 c, uint layer) { return unit(hash(uvec3(uvec2(c), layer))) * 2.0 - 1.0; }

// 2-D value noise in the surface's own coordinates with quintic fade, and its gradient:
// (value, d/du, d/dv). One call replaces the three finite-difference calls a relief needs.
// p is in lattice cells from the corner of cell `origin`.
vec3 valueNoise(vec2 p, ivec2 origin, uint layer) {
  vec2 fl = floor(p);
  ivec2 i = ivec2(fl) + origin;
  vec2 f = p - fl;
  vec2 u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
  vec2 du = 30.0 * f * f * (f * (f - 2.0) + 1.0);
  float a = lattice(i, layer), b = lattice(i + ivec2(1, 0), layer);
  float c = lattice(i + ivec2(0, 1), layer), d = lattice(i + ivec2(1, 1), layer);
  float k1 = b - a, k2 = c - a, k4 = a - b - c + d;
  return vec3(a + k1 * u.x + k2 * u.y + k4 * u.x * u.y, du * (vec2(k1, k2) + k4 * u.yx));
}

// Multi-octave noise with unit std at full resolution, and its gradient per metre. Octaves
// finer than about two pixel footprints fade out, as the pixel's own area would average them
// away (no aliasing).
vec3 fbm(vec2 r, float finest, int octaves, float footprint, uint layer, int field) {
  vec3 sum = vec3(0.0);
  float lambda = finest;
  int cell = u_lattice_cell[field];
  float frac = u_lattice_frac[field];
  for (int k = 0; k < octaves; ++k) {  // constant bounds: llvmpipe unrolls it
    float keep = smoothstep(1.0, 2.0, lambda / footprint);
    vec3 n = valueNoise(vec2(frac, 0.0) + r / lambda, ivec2(cell, 0), layer + uint(k));  // each octave its own lattice
    sum += keep * vec3(n.x, n.yz / lambda);
    lambda *= 2.0;
    frac = 0.5 * (frac + float(cell & 1));  // the next octave's cells are twice as long
    cell >>= 1;
  }
  return sum / (sqrt(float(max(octaves, 1))) * NOISE_STD);
}

#if SPECULAR
// GGX microfacet specular BRDF with Schlick's Fresnel and Smith–Schlick shadowing.
float ggx(vec3 n, vec3 v, vec3 l, float f0, float alpha) {
  vec3 h = normalize(v + l);
  float nl = max(dot(n, l), 1e-4), nv = max(dot(n, v), 1e-4), nh = max(dot(n, h), 0.0);
  float a2 = alpha * alpha;
  float q = nh * nh * (a2 - 1.0) + 1.0;
  float d = a2 / (PI * q * q);
  float k = alpha * 0.5;
  float g = nl / (nl * (1.0 - k) + k) * nv / (nv * (1.0 - k) + k);
  float m = 1.0 - max(dot(v, h), 0.0);
  float m2 = m * m;
  float f = f0 + (1.0 - f0) * m2 * m2 * m;
  return d * g * f / (4.0 * nl * nv);
}
#endif

struct Surface {
  float rho;       // diffuse albedo
  float f0;        // specular reflectance at normal incidence
  float alpha;     // specular roughness
  vec3 n;          // shading normal
  float slope_var; // variance of the relief's slope within the pixel (a surface cache's; else 0)
};

// A patch field: 1 inside the patches that cover the share of the surface whose threshold is
// `level`, 0 outside, with soft edges.
float patches(vec2 uv, float level, float scale, float footprint, uint layer, int field) {
  return smoothstep(level - 0.1, level + 0.1, fbm(uv, scale, 2, footprint, layer, field).x);
}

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
#endif

Surface surfaceAt(vec2 uv, vec3 n, vec3 t_u, float footprint) {
  Surface s;
  s.slope_var = 0.0;
#if SURFACE_CACHE
  vec4 baked = texture(u_cache, v_cache);  // a cached surface does not move: uv is v_surface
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

// Radiance towards the viewer from irradiance `e` (W/m², already times cos incidence) arriving
// from direction l.
float shade(Surface s, vec3 v, vec3 l, float e_normal) {
  float cos_i = dot(s.n, l);
  if (cos_i <= 0.0) return 0.0;
#if SURFACE_CACHE
  // The pixel's facets scatter about its mean normal: to second order in their slopes the
  // diffuse light falls by 1 − var/2, and a glaze's lobe widens as α² + var.
  float brdf = s.rho / PI * (1.0 - 0.5 * s.slope_var);
#if SPECULAR
  brdf += ggx(s.n, v, l, s.f0, sqrt(s.alpha * s.alpha + s.slope_var));
#endif
#else
  float brdf = s.rho / PI;
#if SPECULAR
  brdf += ggx(s.n, v, l, s.f0, s.alpha);
#endif
#endif
  return brdf * e_normal * cos_i;
}

#if PROJECTOR >= 0
// The pattern at t (tangent-plane units) as a pixel of `sigma` ≥ the dots' own σ sees it: its
// light spread over the wider σ, none of it lost.
float projectorPattern(vec2 t, float sigma) {
  float pitch = u_sl_shape.x, spread = u_sl_shape.y / sigma;
#if PROJECTOR == 2  // lines along the projector's y
  float du = t.x - pitch * floor(t.x / pitch + 0.5);
  return spread * exp(-du * du / (2.0 * sigma * sigma));
#else
  vec2 cell = floor(t / pitch + 0.5);
  vec2 centre = cell * pitch;
  float brightness = 1.0;
#if PROJECTOR == 1  // speckle: one dot per cell, at a random place, of random brightness
  uint h = hash(uvec3(ivec3(ivec2(cell), 77)));
  centre += (vec2(unit(h), unit(hash(uvec3(h, 1u, 2u)))) - 0.5) * 0.5 * pitch;
  brightness = 0.5 + unit(hash(uvec3(h, 3u, 4u)));
#endif
  vec2 d = t - centre;
  return brightness * spread * spread * exp(-dot(d, d) / (2.0 * sigma * sigma));
#endif
}
#endif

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
  Surface a = surfaceAt(v_surface + u_flow_shifts.xy - vec2(deviation * u_flow_phases.x, 0.0), n, t_u, footprint);
  Surface b = surfaceAt(v_surface + u_flow_shifts.zw - vec2(deviation * u_flow_phases.y, 0.0), n, t_u, footprint);
  float wa = u_flow_phases.z, wb = u_flow_phases.w;
  Surface s;
  // Two independent textures blended keep their contrast only if rescaled: σ·√(wa² + wb²).
  s.rho = clamp(u_m0.x + (wa * (a.rho - u_m0.x) + wb * (b.rho - u_m0.x)) / sqrt(wa * wa + wb * wb), 0.0, 1.0);
  s.f0 = wa * a.f0 + wb * b.f0;
  s.alpha = wa * a.alpha + wb * b.alpha;
  s.n = normalize(wa * a.n + wb * b.n);
  s.slope_var = 0.0;
#else
  Surface s = surfaceAt(v_surface, n, t_u, footprint);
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
)";

// A full-screen triangle, for the passes that write a surface cache.
inline constexpr const char* kFullScreen = R"(
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

// A surface cache's box filter: texel (i, j) the mean of the fine grid's texels i − 1 … i,
// j − 1 … j (a pixel's side, centred at (i·τ, j·τ)), as one bilinear fetch at the corner
// they share.
inline constexpr const char* kBoxFilter = R"(
uniform sampler2D u_fine;
out vec4 o_mean;
void main() {
  vec2 texel = 1.0 / vec2(textureSize(u_fine, 0));
  vec2 c = gl_FragCoord.xy - 0.5;
  o_mean = texture(u_fine, c * texel);
}
)";

}  // namespace tunnelsim::render::shaders
