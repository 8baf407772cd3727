// The surface fragment shader, part 1 of 5: its constants, uniforms, inputs and outputs. The
// five parts are one program (render/CMakeLists.txt joins them), specialised per material and
// lighting by defines (shaderDefines in renderer_gl.cpp): llvmpipe runs every branch of an
// uber-shader with masked lanes, so a feature that is off must not be in the program at all.
// Expects the defines TEXTURE_OCTAVES, RELIEF, TILES, SEAMS, WET, WORN, FOAM, SHEAR, SPECULAR,
// WET_LAYER, WORN_LAYER, FOAM_LAYER, SPOTS (BEAM_COSINE), LAMPS (with LAMPS_NEAR, LAMPS_FAR,
// LAMP_FIELD), PROJECTOR (-1 off, else the pattern), LASER_SPECKLE, SPECKLE_LAYER, FOG, BAKE,
// SURFACE_CACHE, and the noise fields' indices (NoiseField in renderer_gl.hpp) before it. Loop counts
// are defines too: llvmpipe unrolls a constant loop and runs a uniform-bounded one lane-masked.
// Lights and surface points are relative to the camera (v_offset); a noise field's lattice is
// placed by where the view's origin falls on its finest octave (u_lattice_cell, u_lattice_frac,
// along u), worked out in double precision on the CPU.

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
