// The surface fragment shader, part 4 of 5: how a surface sends light back (Lambert and a GGX
// glaze) and the laser's pattern.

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

