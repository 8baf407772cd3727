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
const float PI = 3.14159265358979;
const float NOISE_STD = 0.37;  // std of one octave of the value noise below
uniform vec4 u_material[MAX_MATERIALS];  // albedo, contrast, grain_m, octaves
uniform int u_spot_count;
uniform vec3 u_spot_pos[MAX_SPOTS];
uniform vec3 u_spot_axis[MAX_SPOTS];
uniform vec2 u_spot_beam[MAX_SPOTS];  // intensity W/sr, cos exponent
uniform float u_ambient;
uniform vec3 u_camera_world;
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
float lattice(ivec3 c) { return float(hash(uvec3(c))) * (2.0 / 4294967295.0) - 1.0; }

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

// Multi-octave texture with unit std at full resolution. Octaves finer than about two pixel
// footprints fade out, as the pixel's own area would average them away (no aliasing).
float albedoTexture(vec3 p, vec4 m, float footprint) {
  float sum = 0.0;
  float lambda = m.z;
  int octaves = int(m.w);
  for (int k = 0; k < octaves; ++k) {
    float keep = smoothstep(1.0, 2.0, lambda / footprint);
    sum += keep * valueNoise(p / lambda + float(k) * vec3(17.31, 31.77, 47.13));
    lambda *= 2.0;
  }
  return sum / (sqrt(float(max(octaves, 1))) * NOISE_STD);
}

void main() {
  vec4 m = u_material[v_material];
  float footprint = max(length(dFdx(v_world)), length(dFdy(v_world)));
  float rho = clamp(m.x * (1.0 + m.y * albedoTexture(v_world, m, footprint)), 0.0, 1.0);

  vec3 n = normalize(v_normal);
  if (dot(n, u_camera_world - v_world) < 0.0) n = -n;  // meshes may face either way
  float irradiance = u_ambient;
  for (int s = 0; s < u_spot_count; ++s) {
    vec3 to_light = u_spot_pos[s] - v_world;
    float d2 = dot(to_light, to_light);
    vec3 l = to_light * inversesqrt(d2);
    float cos_beam = max(dot(-l, u_spot_axis[s]), 0.0);
    float cos_incidence = max(dot(n, l), 0.0);
    irradiance += u_spot_beam[s].x * pow(cos_beam, u_spot_beam[s].y) * cos_incidence / d2;
  }
  o_out = vec4(rho / PI * irradiance, v_camera.z, length(v_camera), float(v_material));
}
)";

}  // namespace tunnelsim::render::shaders
