// The vertex shader of every scene-drawing program, specialised as its fragment shader is.
// Expects CHUNK_M, SPOTS and LAMPS_NEAR before it. Positions arrive as a chunk index along x (an exact integer) and
// an offset within the chunk, and leave relative to the camera: a float is then as fine 40 km
// down the sewer as at its start.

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
