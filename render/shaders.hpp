#pragma once
// GLSL 3.30 core sources of the tunnel renderer.

namespace tunnelsim::render::shaders {

inline constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in int a_material;
uniform vec3 u_camera_world;
uniform mat3 u_R_camera_world;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_size;
uniform vec2 u_near_far;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_camera;
flat out int v_material;
void main() {
  // Camera-relative first, so that float precision is spent near the camera.
  vec3 pc = u_R_camera_world * (a_position - u_camera_world);
  v_world = a_position;
  v_normal = a_normal;
  v_camera = pc;
  v_material = a_material;
  float n = u_near_far.x, f = u_near_far.y;
  // Image y (down) maps to window y, so glReadPixels' first row is the image's top row.
  gl_Position = vec4(2.0 * u_intrinsics.x / u_size.x * pc.x + (2.0 * u_intrinsics.z / u_size.x - 1.0) * pc.z,
                     2.0 * u_intrinsics.y / u_size.y * pc.y + (2.0 * u_intrinsics.w / u_size.y - 1.0) * pc.z,
                     (f + n) / (f - n) * pc.z - 2.0 * f * n / (f - n),
                     pc.z);
}
)";

inline constexpr const char* kFragment = R"(#version 330 core
const int MAX_MATERIALS = 16;
const int MAX_SPOTS = 4;
const int LAMPS_EACH_SIDE = 4;
const float PI = 3.14159265358979;
const float NOISE_STD = 0.37;  // std of one octave of the value noise below
// Per material, four vec4: (albedo, contrast, grain, octaves), (relief, relief scale,
// specular, roughness), (tile size, grout width, grout albedo, wet threshold),
// (wet scale, wet darkening, -, -).
uniform vec4 u_material[MAX_MATERIALS * 4];
uniform int u_spot_count;
uniform vec3 u_spot_pos[MAX_SPOTS];
uniform vec3 u_spot_axis[MAX_SPOTS];
uniform vec2 u_spot_beam[MAX_SPOTS];  // intensity W/sr, cos exponent
uniform vec4 u_lamps;                 // spacing, first x, y, z
uniform float u_lamp_intensity;       // W/sr, isotropic; 0: no lamps
uniform float u_scene_length;
uniform float u_ambient;
uniform vec3 u_camera_world;
uniform bool u_sl_on;
uniform mat3 u_sl_R;                  // world -> projector
uniform vec3 u_sl_pos;
uniform int u_sl_pattern;             // 0 dot grid, 1 speckle, 2 lines
uniform vec4 u_sl_shape;              // pitch, sigma, tan(half fov), peak intensity
in vec3 v_world;
in vec3 v_normal;
in vec3 v_camera;
flat in int v_material;
layout(location = 0) out vec4 o_out;

uint hash(uvec3 q) {
  uint h = q.x * 0x8da6b343u ^ q.y * 0xd8163841u ^ q.z * 0xcb1ab31fu;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return h;
}
float unit(uint h) { return float(h) * (1.0 / 4294967295.0); }
float lattice(ivec3 c) { return unit(hash(uvec3(c))) * 2.0 - 1.0; }

// Value noise with quintic fade: smooth, no grid artefacts at the scales the sensor resolves.
float valueNoise(vec3 p) {
  vec3 fl = floor(p);
  ivec3 i = ivec3(fl);
  vec3 f = p - fl;
  vec3 u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
  float x00 = mix(lattice(i), lattice(i + ivec3(1, 0, 0)), u.x);
  float x10 = mix(lattice(i + ivec3(0, 1, 0)), lattice(i + ivec3(1, 1, 0)), u.x);
  float x01 = mix(lattice(i + ivec3(0, 0, 1)), lattice(i + ivec3(1, 0, 1)), u.x);
  float x11 = mix(lattice(i + ivec3(0, 1, 1)), lattice(i + ivec3(1, 1, 1)), u.x);
  return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z);
}

// Multi-octave noise with unit std at full resolution. Octaves finer than about two pixel
// footprints fade out, as the pixel's own area would average them away (no aliasing).
float fbm(vec3 p, float finest, int octaves, float footprint, vec3 seed) {
  float sum = 0.0;
  float lambda = finest;
  for (int k = 0; k < octaves; ++k) {
    float keep = smoothstep(1.0, 2.0, lambda / footprint);
    sum += keep * valueNoise(p / lambda + float(k) * vec3(17.31, 31.77, 47.13) + seed);
    lambda *= 2.0;
  }
  return sum / (sqrt(float(max(octaves, 1))) * NOISE_STD);
}

// GGX microfacet specular BRDF with Schlick's Fresnel and Smith–Schlick shadowing.
float ggx(vec3 n, vec3 v, vec3 l, float f0, float alpha) {
  vec3 h = normalize(v + l);
  float nl = max(dot(n, l), 1e-4), nv = max(dot(n, v), 1e-4), nh = max(dot(n, h), 0.0);
  float a2 = alpha * alpha;
  float d = a2 / (PI * pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
  float k = alpha * 0.5;
  float g = nl / (nl * (1.0 - k) + k) * nv / (nv * (1.0 - k) + k);
  float f = f0 + (1.0 - f0) * pow(1.0 - max(dot(v, h), 0.0), 5.0);
  return d * g * f / (4.0 * nl * nv);
}

struct Surface {
  float rho;       // diffuse albedo
  float f0;        // specular reflectance at normal incidence
  float alpha;     // specular roughness
  vec3 n;          // shading normal
};

// Coordinates in the plane of the surface, for tiles: the two world axes the normal lies
// least along.
vec2 planeCoords(vec3 p, vec3 n) {
  vec3 a = abs(n);
  if (a.z >= a.x && a.z >= a.y) return p.xy;
  if (a.y >= a.x) return p.xz;
  return p.yz;
}

Surface surfaceAt(vec3 p, vec3 n, vec3 view, float footprint) {
  vec4 m0 = u_material[4 * v_material], m1 = u_material[4 * v_material + 1];
  vec4 m2 = u_material[4 * v_material + 2], m3 = u_material[4 * v_material + 3];
  Surface s;
  s.rho = m0.x * (1.0 + m0.y * fbm(p, m0.z, int(m0.w), footprint, vec3(0.0)));
  s.f0 = m1.z;
  s.alpha = max(m1.w, 0.01);
  s.n = n;
  float relief = m1.x;

  if (m2.x > 0.0) {  // tiles: matte grout lines between glazed faces
    vec2 uv = planeCoords(p, n) / m2.x;
    vec2 edge = min(fract(uv), 1.0 - fract(uv)) * m2.x;  // distance to the nearest grout centre line
    float half_w = 0.5 * m2.y;
    float grout = 1.0 - smoothstep(half_w - footprint, half_w + footprint, min(edge.x, edge.y));
    s.rho = mix(s.rho, m2.z, grout);
    s.f0 = mix(s.f0, 0.0, grout);
  }
  if (m2.w < 1e8) {  // water film in patches: darker, a near-perfect mirror, relief drowned
    float patch = fbm(p, m3.x, 2, footprint, vec3(91.7, 5.3, 63.1));
    float wet = smoothstep(m2.w - 0.1, m2.w + 0.1, patch);
    s.rho *= 1.0 - m3.y * wet;
    s.f0 = mix(s.f0, 0.02, wet);
    s.alpha = mix(s.alpha, 0.02, wet);
    relief *= 1.0 - wet;
  }
  if (relief > 0.0) {  // height field -> tilted normal (finite differences along the surface)
    vec3 t1 = normalize(abs(n.x) < 0.9 ? cross(n, vec3(1, 0, 0)) : cross(n, vec3(0, 1, 0)));
    vec3 t2 = cross(n, t1);
    float e = 0.25 * m1.y;
    float fp = max(footprint, 1e-6);
    float h0 = fbm(p, m1.y, 3, fp, vec3(7.1, 3.3, 9.9));
    float h1 = fbm(p + e * t1, m1.y, 3, fp, vec3(7.1, 3.3, 9.9));
    float h2 = fbm(p + e * t2, m1.y, 3, fp, vec3(7.1, 3.3, 9.9));
    s.n = normalize(n - relief * ((h1 - h0) * t1 + (h2 - h0) * t2) / e);
  }
  s.rho = clamp(s.rho, 0.0, 1.0);
  return s;
}

// Radiance towards the viewer from irradiance `e` (W/m², already times cos incidence) arriving
// from direction l.
float shade(Surface s, vec3 v, vec3 l, float e_normal) {
  float cos_i = dot(s.n, l);
  if (cos_i <= 0.0) return 0.0;
  float brdf = s.rho / PI;
  if (s.f0 > 0.0) brdf += ggx(s.n, v, l, s.f0, s.alpha);
  return brdf * e_normal * cos_i;
}

float projectorPattern(vec2 t) {
  float pitch = u_sl_shape.x, sigma = u_sl_shape.y;
  if (u_sl_pattern == 2) {  // lines along the projector's y
    float du = t.x - pitch * floor(t.x / pitch + 0.5);
    return exp(-du * du / (2.0 * sigma * sigma));
  }
  vec2 cell = floor(t / pitch + 0.5);
  vec2 centre = cell * pitch;
  float brightness = 1.0;
  if (u_sl_pattern == 1) {  // speckle: one dot per cell, at a random place, of random brightness
    uint h = hash(uvec3(ivec3(ivec2(cell), 77)));
    centre += (vec2(unit(h), unit(hash(uvec3(h, 1u, 2u)))) - 0.5) * 0.5 * pitch;
    brightness = 0.5 + unit(hash(uvec3(h, 3u, 4u)));
  }
  vec2 d = t - centre;
  return brightness * exp(-dot(d, d) / (2.0 * sigma * sigma));
}

void main() {
  float footprint = max(length(dFdx(v_world)), length(dFdy(v_world)));
  vec3 n = normalize(v_normal);
  vec3 view = normalize(u_camera_world - v_world);
  if (dot(n, view) < 0.0) n = -n;  // meshes may face either way
  Surface s = surfaceAt(v_world, n, view, footprint);

  float radiance = s.rho / PI * u_ambient;
  for (int i = 0; i < u_spot_count; ++i) {
    vec3 to_light = u_spot_pos[i] - v_world;
    float d2 = dot(to_light, to_light);
    vec3 l = to_light * inversesqrt(d2);
    float beam = pow(max(dot(-l, u_spot_axis[i]), 0.0), u_spot_beam[i].y);
    radiance += shade(s, view, l, u_spot_beam[i].x * beam / d2);
  }
  if (u_lamp_intensity > 0.0) {
    float spacing = u_lamps.x;
    float k0 = floor((v_world.x - u_lamps.y) / spacing + 0.5);
    for (int k = -LAMPS_EACH_SIDE; k <= LAMPS_EACH_SIDE; ++k) {
      float x = u_lamps.y + (k0 + float(k)) * spacing;
      if (x < 0.0 || x > u_scene_length) continue;
      vec3 to_light = vec3(x, u_lamps.z, u_lamps.w) - v_world;
      float d2 = dot(to_light, to_light);
      radiance += shade(s, view, to_light * inversesqrt(d2), u_lamp_intensity / d2);
    }
  }
  if (u_sl_on) {
    vec3 q = u_sl_R * (v_world - u_sl_pos);
    if (q.z > 0.0) {
      vec2 t = q.xy / q.z;
      if (abs(t.x) <= u_sl_shape.z && abs(t.y) <= u_sl_shape.z) {
        vec3 to_light = u_sl_pos - v_world;
        float d2 = dot(to_light, to_light);
        radiance += shade(s, view, to_light * inversesqrt(d2), u_sl_shape.w * projectorPattern(t) / d2);
      }
    }
  }
  o_out = vec4(radiance, v_camera.z, length(v_camera), float(v_material));
}
)";

}  // namespace tunnelsim::render::shaders
