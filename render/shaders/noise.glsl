// The surface fragment shader, part 2 of 5: 2-D value noise in the surface's own coordinates,
// its octaves, and the patch fields made of it.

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


// A patch field: 1 inside the patches that cover the share of the surface whose threshold is
// `level`, 0 outside, with soft edges.
float patches(vec2 uv, float level, float scale, float footprint, uint layer, int field) {
  return smoothstep(level - 0.1, level + 0.1, fbm(uv, scale, 2, footprint, layer, field).x);
}
