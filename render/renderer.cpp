#include "render/renderer.hpp"


#include <fmt/format.h>

#include "render/noise.hpp"
#include "render/shaders.hpp"
#include "render/surface_cache.hpp"
#include "render/water.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace tunnelsim::render {

Intrinsics Intrinsics::centred(int side, double f_px) {
  return Intrinsics{side, side, f_px, f_px, 0.5 * side, 0.5 * side};
}

double Projector::zeroOrderPeakIntensity() const {
  return zero_order_w / (2 * M_PI * sigma_rad * sigma_rad);
}

double Projector::peakIntensity() const {
  const double span = 2 * std::tan(half_fov_rad);      // pattern width in tangent-plane units
  const double elements = span / pitch_rad;            // dots (or lines) across
  if (pattern == PatternKind::Lines) {
    // Each line carries power/elements along its length `span`, Gaussian across.
    return power_w / elements / (span * std::sqrt(2 * M_PI) * sigma_rad);
  }
  return power_w / (elements * elements) / (2 * M_PI * sigma_rad * sigma_rad);
}

namespace {

GLuint compile(const GlApi& gl, GLenum kind, const char* source) {
  const GLuint shader = gl.CreateShader(kind);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    gl.DeleteShader(shader);
    throw GlError(fmt::format("Renderer: shader does not compile: {}", log));
  }
  return shader;
}

GLuint link(const GlApi& gl, const char* vertex, const char* fragment) {
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    throw GlError(fmt::format("Renderer: program does not link: {}", log));
  }
  return program;
}

}  // namespace

/// A compiled program and the uniform locations it is driven by.
struct Renderer::Program {
  GLuint id = 0;
  GLint R_camera_world, camera_chunk, camera_local, ambient, spot_pos, spot_axis, spot_beam, lamp_pos,
      far_lamp_pos, lamp_intensity, sl_R, sl_pos, sl_shape, sl_extra, lattice_cell, lattice_frac, phase, flow_phases, flow_shifts,
      cache_map;
};

constexpr GLenum kOutputs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                               GL_COLOR_ATTACHMENT3};

/// Material, spot count, cosine beams, near and far lamps, projector pattern (-1: off), speckle,
/// drawn from a surface cache.
using ProgramKey = std::array<int, 8>;

/// The probe the surface cache reads the view from: this many pixels a side.
constexpr int kProbeSide = 16;

namespace {

/// Vertex positions go to the GPU as a chunk index along x and a float offset within it.
constexpr double kChunkM = 16.0;

struct Chunked {
  int chunk;
  float offset;
};
Chunked chunked(double x) {
  const double chunk = std::clamp(std::floor(x / kChunkM), -2e9, 2e9);  // 3·10¹⁰ m either way
  return {int(chunk), float(x - chunk * kChunkM)};
}

}  // namespace

/// Where the vertex shader puts the camera (u_camera_chunk, u_camera_local, u_R_camera_world),
/// worked out once a frame for every program that draws it.
struct Renderer::Placement {
  Eigen::Vector3d position;
  Chunked x;
  float local[3];
  Eigen::Matrix3f R_camera_world;
  explicit Placement(const Eigen::Isometry3d& T_world_camera)
      : position(T_world_camera.translation()), x(chunked(position.x())),
        local{x.offset, float(position.y()), float(position.z())},
        R_camera_world(T_world_camera.linear().transpose().cast<float>()) {}
  void set(const GlApi& gl, GLint R, GLint chunk, GLint camera_local) const {
    gl.UniformMatrix3fv(R, 1, GL_FALSE, R_camera_world.data());
    gl.Uniform1i(chunk, x.chunk);
    gl.Uniform3fv(camera_local, 1, local);
  }
};

struct Renderer::Gl {
  GLuint vao = 0, vbo = 0, fbo = 0, radiance = 0, depth_out = 0, laser_irradiance = 0, laser_response = 0, depth = 0;
  TriangleIndex triangles;  ///< the vertex buffer holds the scene's vertices in its order
  std::vector<Eigen::Vector3d> corners;  ///< the vertices' positions, for culling on the CPU
  std::vector<std::pair<size_t, size_t>> in_view;  ///< per span, this frame's triangles to draw (kept buffer)
  Bounds bounds;
  std::vector<Material> materials;
  LampOptions lamps;
  double fog_per_m = 0;  ///< the air's extinction (0: clear, no FOG in the shaders)
  double scene_length = 0;
  std::map<ProgramKey, Program> programs;

  /// A material's surface cache: the fine grid the bake samples and its box means.
  struct CacheSlot {
    std::optional<CacheRegion> region;  ///< what the textures hold (none: nothing baked yet)
    double baked_at_v = 0, swing_m = 0;   ///< the view's centre along v at the bake, and how far it strayed since
    GLuint fine = 0, filtered = 0, fbo_fine = 0, fbo_filtered = 0, bake_program = 0;
    GLint bake_params = -1, lattice_cell = -1, lattice_frac = -1;
  };
  std::array<CacheSlot, kMaxMaterials> caches;
  SurfaceCacheShape cache_shape;
  GLuint probe_fbo = 0, probe_color = 0, probe_depth = 0, probe_program = 0, filter_program = 0;
  GLint probe_R = -1, probe_chunk = -1, probe_local = -1, probe_material = -1;
  std::array<float, 4 * kProbeSide * kProbeSide> probe{};
};

namespace {

/// Every spot a cos¹ beam (a bare LED die).
bool cosineBeams(const Lighting& lighting) {
  return std::all_of(lighting.spots.begin(), lighting.spots.end(),
                     [](const SpotLight& s) { return s.cos_exponent == 1.0; });
}

/// The projector is on and its light speckles.
bool laserSpeckle(const Lighting& lighting) { return lighting.projector && lighting.projector->speckle_contrast > 0; }

/// The projector's pattern, -1 when it is off.
int projectorPattern(const Lighting& lighting) {
  return lighting.projector ? static_cast<int>(lighting.projector->pattern) : -1;
}

/// The noise fields whose lattices the fragment shader places by the view's origin (it gets
/// these indices as defines).
enum NoiseField : int { kTextureField, kReliefField, kWetField, kWornField, kFoamField, kSpeckleField, kNoiseFields };

/// Where the view's origin `origin_m` along u falls on each field's finest lattice: its cell
/// and the fraction of that cell before it. The shader halves both per coarser octave, exact
/// while the cell fits an int (40 km of a 20 µm grain); beyond, the texture repeats.
struct Lattices {
  GLint cell[kNoiseFields] = {};
  float frac[kNoiseFields] = {};
};
Lattices lattices(const Material& m, double speckle_cell_m, double origin_m) {
  Lattices out;
  const double finest_m[kNoiseFields] = {m.grain_m,      m.relief_scale_m, m.wet_scale_m,
                                         m.worn_scale_m, m.foam_scale_m,   speckle_cell_m};
  for (int f = 0; f < kNoiseFields; ++f) {
    if (!(finest_m[f] > 0)) continue;
    const double cells = origin_m / finest_m[f], whole = std::floor(cells);
    if (!std::isfinite(whole)) continue;
    out.cell[f] = GLint(uint32_t(int64_t(std::fmod(whole, 4294967296.0))));  // modulo 2³², as the hash reads it
    out.frac[f] = float(cells - whole);
  }
  return out;
}

/// Where `origin_m` falls within a period (0: no period).
double phaseIn(double origin_m, double period_m) {
  return period_m > 0 ? origin_m - period_m * std::floor(origin_m / period_m) : 0.0;
}

/// A convex polygon of at most 12 corners, on the stack: clipping runs every frame.
struct Polygon {
  std::array<Eigen::Vector3d, 12> p;
  int n = 0;
  void add(const Eigen::Vector3d& v) { p[n++] = v; }
};

/// The part of `face` where sign·(p[axis] − limit) ≤ 0 (Sutherland–Hodgman; one plane adds
/// at most one corner).
Polygon clip(const Polygon& face, int axis, double sign, double limit) {
  Polygon kept;
  for (int i = 0; i < face.n; ++i) {
    const Eigen::Vector3d &a = face.p[i], &b = face.p[(i + 1) % face.n];
    const double da = sign * (a[axis] - limit), db = sign * (b[axis] - limit);
    if (da <= 0) kept.add(a);
    if ((da < 0) != (db < 0) && da != db) kept.add(a + (b - a) * (da / (da - db)));
  }
  return kept;
}

/// The x the camera can see of a tunnel inside `bounds`: its view pyramid (to the far plane)
/// clipped to the box across the tunnel (y, z); empty (x0 > x1) when none of it is inside.
std::pair<double, double> xSpanInView(const Eigen::Isometry3d& T_world_camera, const Intrinsics& k, double far_m,
                                      const Bounds& bounds) {
  const Eigen::Vector3d apex = T_world_camera.translation();
  std::array<Eigen::Vector3d, 4> corners;
  const double px[4] = {0, double(k.width), double(k.width), 0}, py[4] = {0, 0, double(k.height), double(k.height)};
  for (int i = 0; i < 4; ++i) {
    corners[i] = T_world_camera * (far_m * Eigen::Vector3d((px[i] - k.cx) / k.fx, (py[i] - k.cy) / k.fy, 1.0));
  }
  std::array<Polygon, 5> faces;
  for (const Eigen::Vector3d& c : corners) faces[0].add(c);
  for (int i = 0; i < 4; ++i) {
    faces[i + 1].add(apex);
    faces[i + 1].add(corners[i]);
    faces[i + 1].add(corners[(i + 1) % 4]);
  }
  // Every vertex of the clipped pyramid lies on one of its own faces (the box's sides are all
  // parallel to x, so no three of them meet), so clipping each face finds them all.
  constexpr double kSlack = 1e-3;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (Polygon& face : faces) {
    for (int axis : {1, 2}) {
      face = clip(face, axis, 1.0, bounds.max[axis] + kSlack);
      face = clip(face, axis, -1.0, bounds.min[axis] - kSlack);
    }
    for (int i = 0; i < face.n; ++i) {
      x0 = std::min(x0, face.p[i].x());
      x1 = std::max(x1, face.p[i].x());
    }
  }
  return {x0 - kSlack, x1 + kSlack};
}

/// Whether any of triangles [first, last) may have a pixel in the view: none does when all
/// three corners of each lie beyond one face of the view's pyramid (a pixel of slack on each
/// side), so leaving such a span undrawn changes no pixel and saves its draw call.
bool anyInView(const std::vector<Eigen::Vector3d>& corners, size_t first, size_t last,
               const Eigen::Isometry3d& T_camera_world, const Intrinsics& k, double near_m, double far_m) {
  const double left = (-1.0 - k.cx) / k.fx, right = (k.width + 1.0 - k.cx) / k.fx;
  const double top = (-1.0 - k.cy) / k.fy, bottom = (k.height + 1.0 - k.cy) / k.fy;
  for (size_t t = first; t < last; ++t) {
    int beyond[6] = {};
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d q = T_camera_world * corners[3 * t + c];
      beyond[0] += q.x() < left * q.z();
      beyond[1] += q.x() > right * q.z();
      beyond[2] += q.y() < top * q.z();
      beyond[3] += q.y() > bottom * q.z();
      beyond[4] += q.z() < near_m;
      beyond[5] += q.z() > far_m;
    }
    if (std::none_of(beyond, beyond + 6, [](int n) { return n == 3; })) return true;
  }
  return false;
}

/// The specialisation of the fragment shader for one material under one set of lights.
std::string shaderDefines(const Material& m, const Lighting& lighting, int lamps_near, int lamps_far,
                          double fog_per_m, bool cached = false, bool bake = false) {
  const bool wet = m.wet_fraction > 0;
  const std::pair<const char*, std::string> defines[] = {
      {"SURFACE_CACHE", std::to_string(int(cached))},
      {"BAKE", std::to_string(int(bake))},
      {"TEXTURE_OCTAVES", std::to_string(m.contrast != 0 ? m.octaves : 0)},
      {"RELIEF", std::to_string(int(m.relief_m > 0))},
      {"TILES", std::to_string(int(m.tile_size_m > 0))},
      {"SEAMS", std::to_string(int(m.seam_pitch_m > 0 || m.seam_pitch_around_m > 0))},
      {"WET", std::to_string(int(wet))},
      {"WORN", std::to_string(int(m.worn_fraction > 0))},
      {"FOAM", std::to_string(int(m.foam_fraction > 0))},
      {"SHEAR", std::to_string(int(shears(m)))},
      {"SPECULAR", std::to_string(int(m.specular > 0 || wet))},
      {"SPOTS", std::to_string(lighting.spots.size())},
      {"BEAM_COSINE", std::to_string(int(cosineBeams(lighting)))},
      {"LAMPS", std::to_string(int(lamps_near + lamps_far > 0))},
      {"LAMPS_NEAR", std::to_string(lamps_near)},
      {"LAMPS_FAR", std::to_string(lamps_far)},
      {"PROJECTOR", std::to_string(projectorPattern(lighting))},
      {"LASER_SPECKLE", std::to_string(int(laserSpeckle(lighting)))},
      {"FOG", std::to_string(int(fog_per_m > 0))},
      {"WET_LAYER", std::to_string(kWetLayer) + "u"},
      {"WORN_LAYER", std::to_string(kWornLayer) + "u"},
      {"FOAM_LAYER", std::to_string(kFoamLayer) + "u"},
      {"SPECKLE_LAYER", std::to_string(kSpeckleLayer) + "u"},
      {"TEXTURE_FIELD", std::to_string(kTextureField)},
      {"RELIEF_FIELD", std::to_string(kReliefField)},
      {"WET_FIELD", std::to_string(kWetField)},
      {"WORN_FIELD", std::to_string(kWornField)},
      {"FOAM_FIELD", std::to_string(kFoamField)},
      {"SPECKLE_FIELD", std::to_string(kSpeckleField)},
      {"NOISE_FIELDS", std::to_string(kNoiseFields)},
  };
  std::string out;
  for (const auto& [name, value] : defines) out += fmt::format("#define {} {}\n", name, value);
  return out;
}

/// The material's own uniforms (what the fragment shader reads as u_m0 … u_m7, u_flow).
void setMaterialUniforms(const GlApi& gl, GLuint program, const Material& m) {
  auto u = [&](const char* name) { return gl.GetUniformLocation(program, name); };
  gl.UseProgram(program);
  gl.Uniform4f(u("u_m0"), float(m.albedo), float(m.contrast), float(m.grain_m), float(m.octaves));
  gl.Uniform4f(u("u_m1"), float(m.relief_m), float(m.relief_scale_m), float(m.specular), float(m.roughness));
  gl.Uniform4f(u("u_m2"), float(m.tile_size_m), float(m.grout_width_m), float(m.grout_albedo),
              float(patchThreshold(m.wet_fraction, kWetLayer)));
  gl.Uniform4f(u("u_m3"), float(m.wet_scale_m), float(m.wet_darkening), 0.f, 0.f);
  gl.Uniform4f(u("u_m4"), float(patchThreshold(m.worn_fraction, kWornLayer)), float(m.worn_scale_m),
              float(m.worn_texture), 0.f);
  gl.Uniform4f(u("u_m5"), float(patchThreshold(m.foam_fraction, kFoamLayer)), float(m.foam_scale_m),
              float(m.foam_albedo), 0.f);
  gl.Uniform4f(u("u_m6"), float(m.seam_pitch_m), float(m.seam_pitch_around_m), float(m.seam_width_m),
              float(m.seam_height_m));
  gl.Uniform4f(u("u_m7"), float(m.seam_albedo), 0.f, 0.f, 0.f);
  gl.Uniform4f(u("u_flow"), float(m.flow_mps), float(m.flow_bank_share), float(m.flow_half_width_m), 0.f);
}

/// A GLSL 3.30 source from its body.
std::string glsl(const std::string& body) { return "#version 330 core\n" + body; }
/// The vertex shader every scene-drawing program shares.
std::string sceneVertexShader() { return glsl(fmt::format("#define CHUNK_M {:.1f}\n", kChunkM) + shaders::kVertex); }

/// The camera's intrinsics and depth range (u_intrinsics, u_size, u_near_far) of a program.
void setProjection(const GlApi& gl, GLuint program, const Intrinsics& k, double near_m, double far_m) {
  auto u = [&](const char* name) { return gl.GetUniformLocation(program, name); };
  gl.UseProgram(program);
  gl.Uniform4f(u("u_intrinsics"), float(k.fx), float(k.fy), float(k.cx), float(k.cy));
  gl.Uniform2f(u("u_size"), float(k.width), float(k.height));
  gl.Uniform2f(u("u_near_far"), float(near_m), float(far_m));
}

/// A material worth a surface cache: it stays put, and it has noise to bake.
bool cacheable(const Material& m) {
  return m.flow_mps == 0 && ((m.contrast != 0 && m.octaves > 0) || m.relief_m > 0);
}

/// A float texture of `width` × `height` texels, filtered bilinearly, with a framebuffer
/// drawing into it.
void floatTarget(const GlApi& gl, int width, int height, GLuint& texture, GLuint& fbo, GLint wrap_s = GL_CLAMP_TO_EDGE) {
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_s);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.GenFramebuffers(1, &fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("Renderer: a surface cache's framebuffer is incomplete");
  }
}

}  // namespace

Renderer::Program& Renderer::program(int material, const Lighting& lighting, int lamps_near, int lamps_far,
                                     bool cached) {
  const GlApi& gl = context_->api();
  const Material& m = gl_->materials[material];
  if (gl_->lamps.intensity_w_sr <= 0) lamps_near = lamps_far = 0;
  // What the specialisation depends on beyond the material (no strings: this runs every frame).
  const ProgramKey key{material,
                       int(lighting.spots.size()),
                       int(cosineBeams(lighting)),
                       lamps_near,
                       lamps_far,
                       projectorPattern(lighting),
                       int(laserSpeckle(lighting)),
                       int(cached)};
  auto it = gl_->programs.find(key);
  if (it != gl_->programs.end()) return it->second;
  const std::string defines = shaderDefines(m, lighting, lamps_near, lamps_far, gl_->fog_per_m, cached);

  Program p;
  p.id = link(gl, sceneVertexShader().c_str(), glsl(defines + shaders::kFragment).c_str());
  auto u = [&](const char* name) { return gl.GetUniformLocation(p.id, name); };
  p.R_camera_world = u("u_R_camera_world");
  p.camera_chunk = u("u_camera_chunk");
  p.camera_local = u("u_camera_local");
  p.ambient = u("u_ambient");
  p.spot_pos = u("u_spot_pos");
  p.spot_axis = u("u_spot_axis");
  p.spot_beam = u("u_spot_beam");
  p.lamp_pos = u("u_lamp_pos");
  p.far_lamp_pos = u("u_far_lamp_pos");
  p.lamp_intensity = u("u_lamp_intensity");
  p.sl_R = u("u_sl_R");
  p.sl_pos = u("u_sl_pos");
  p.sl_shape = u("u_sl_shape");
  p.sl_extra = u("u_sl_extra");
  p.lattice_cell = u("u_lattice_cell");
  p.lattice_frac = u("u_lattice_frac");
  p.phase = u("u_phase");
  p.flow_phases = u("u_flow_phases");
  p.flow_shifts = u("u_flow_shifts");
  p.cache_map = u("u_cache_map");

  setMaterialUniforms(gl, p.id, m);
  gl.Uniform1i(u("u_cache"), 0);  // texture unit 0 (-1 location when not cached: ignored)
  gl.Uniform1f(p.lamp_intensity, float(gl_->lamps.intensity_w_sr));
  gl.Uniform1f(u("u_fog"), float(gl_->fog_per_m));
  setProjection(gl, p.id, intrinsics_, near_m_, far_m_);
  return gl_->programs.emplace(key, p).first->second;
}

Renderer::Renderer(const Scene& scene, Intrinsics intrinsics, double near_m, double far_m, GlBackend backend,
                   bool surface_cache)
    : context_(createHeadlessContext(backend)), gl_(std::make_unique<Gl>()), intrinsics_(intrinsics),
      near_m_(near_m), far_m_(far_m), surface_cache_(surface_cache) {
  const GlApi& gl = context_->api();
  if (scene.materials().size() > kMaxMaterials) {
    throw SceneError(fmt::format("Renderer: at most {} materials per scene", kMaxMaterials));
  }
  gl_->materials = scene.materials();
  gl_->lamps = scene.lamps();
  gl_->fog_per_m = scene.fog().extinction_per_m;
  gl_->scene_length = scene.length();

  // Interleaved vertices in the scene's order (by material, then along x): position and u as
  // chunk offsets, normal, v, tangent, and the chunks.
  struct Packed {
    float p[3], n[3], s[2], t[3];
    GLint chunk[2];
  };
  gl_->triangles = scene.index();
  gl_->bounds = scene.bounds();
  gl_->corners.reserve(scene.vertices().size());
  for (const Vertex& v : scene.vertices()) gl_->corners.push_back(v.p_world);
  std::vector<Packed> packed;
  packed.reserve(scene.vertices().size());
  for (const Vertex& v : scene.vertices()) {
    const Chunked x = chunked(v.p_world.x()), u = chunked(v.surface_m.x());
    packed.push_back({{x.offset, float(v.p_world.y()), float(v.p_world.z())},
                      {v.normal_world.x(), v.normal_world.y(), v.normal_world.z()},
                      {u.offset, float(v.surface_m.y())},
                      {v.tangent_world.x(), v.tangent_world.y(), v.tangent_world.z()},
                      {x.chunk, u.chunk}});
  }
  gl.GenVertexArrays(1, &gl_->vao);
  gl.BindVertexArray(gl_->vao);
  gl.GenBuffers(1, &gl_->vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
  gl.BufferData(GL_ARRAY_BUFFER, packed.size() * sizeof(Packed), packed.data(), GL_STATIC_DRAW);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, p));
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, n));
  gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, s));
  gl.VertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, t));
  gl.VertexAttribIPointer(4, 2, GL_INT, sizeof(Packed), (void*)offsetof(Packed, chunk));
  for (GLuint a = 0; a < 5; ++a) gl.EnableVertexAttribArray(a);

  // Two single-channel float targets, read back without any repacking.
  auto target = [&](GLuint& texture, GLenum attachment) {
    gl.GenTextures(1, &texture);
    gl.BindTexture(GL_TEXTURE_2D, texture);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R32F, intrinsics.width, intrinsics.height, 0, GL_RED, GL_FLOAT, nullptr);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture, 0);
  };
  gl.GenFramebuffers(1, &gl_->fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  target(gl_->radiance, GL_COLOR_ATTACHMENT0);
  target(gl_->depth_out, GL_COLOR_ATTACHMENT1);
  target(gl_->laser_irradiance, GL_COLOR_ATTACHMENT2);
  target(gl_->laser_response, GL_COLOR_ATTACHMENT3);
  gl.GenRenderbuffers(1, &gl_->depth);
  gl.BindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, intrinsics.width, intrinsics.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  gl.DrawBuffers(4, kOutputs);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("Renderer: float framebuffer is incomplete");
  }
  gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl.Enable(GL_DEPTH_TEST);
  gl.Disable(GL_CULL_FACE);
}

Renderer::~Renderer() {
  const GlApi& gl = context_->api();
  context_->makeCurrent();
  for (auto& [key, p] : gl_->programs) gl.DeleteProgram(p.id);
  for (Gl::CacheSlot& c : gl_->caches) {
    if (c.bake_program) gl.DeleteProgram(c.bake_program);
    if (!c.fine) continue;
    const GLuint textures[] = {c.fine, c.filtered}, fbos[] = {c.fbo_fine, c.fbo_filtered};
    gl.DeleteTextures(2, textures);
    gl.DeleteFramebuffers(2, fbos);
  }
  if (gl_->probe_program) {
    gl.DeleteProgram(gl_->probe_program);
    gl.DeleteProgram(gl_->filter_program);
    gl.DeleteFramebuffers(1, &gl_->probe_fbo);
    gl.DeleteTextures(1, &gl_->probe_color);
    gl.DeleteRenderbuffers(1, &gl_->probe_depth);
  }
  gl.DeleteFramebuffers(1, &gl_->fbo);
  gl.DeleteRenderbuffers(1, &gl_->depth);
  gl.DeleteTextures(1, &gl_->radiance);
  gl.DeleteTextures(1, &gl_->depth_out);
  gl.DeleteTextures(1, &gl_->laser_irradiance);
  gl.DeleteTextures(1, &gl_->laser_response);
  gl.DeleteBuffers(1, &gl_->vbo);
  gl.DeleteVertexArrays(1, &gl_->vao);
}

RenderedView Renderer::render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, double time_s) {
  RenderedView view;
  render(T_world_camera, lighting, view, time_s);
  return view;
}

void Renderer::render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, RenderedView& into,
                      double time_s) {
  const GlApi& gl = context_->api();
  if (lighting.spots.size() > kMaxSpots) {
    throw SceneError(fmt::format("Renderer: at most {} spot lights", kMaxSpots));
  }
  // Everything is placed relative to the camera, in double precision here.
  const Placement placement(T_world_camera);
  const Eigen::Vector3d& camera = placement.position;
  const auto [view_x0, view_x1] = xSpanInView(T_world_camera, intrinsics_, far_m_, gl_->bounds);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  gl_->in_view.resize(gl_->triangles.spans.size());
  for (size_t i = 0; i < gl_->triangles.spans.size(); ++i) {
    const auto range = gl_->triangles.along(gl_->triangles.spans[i], view_x0, view_x1);
    const bool seen = anyInView(gl_->corners, range.first, range.second, T_camera_world, intrinsics_, near_m_, far_m_);
    gl_->in_view[i] = seen ? range : std::pair<size_t, size_t>{0, 0};
  }
  std::array<bool, kMaxMaterials> cached{};
  if (surface_cache_) cached = prepareCaches(placement);
  beginFrame(lighting.projector.has_value());
  gl.BindVertexArray(gl_->vao);

  const auto from_camera = [&](const Eigen::Vector3d& p) { return Eigen::Vector3f((p - camera).cast<float>()); };
  float spot_pos[kMaxSpots][3], spot_axis[kMaxSpots][3], spot_beam[kMaxSpots][2];
  for (size_t s = 0; s < lighting.spots.size(); ++s) {
    const SpotLight& spot = lighting.spots[s];
    const Eigen::Vector3f p = from_camera(spot.p_world), axis = spot.axis_world.normalized().cast<float>();
    std::copy(p.data(), p.data() + 3, spot_pos[s]);
    std::copy(axis.data(), axis.data() + 3, spot_axis[s]);
    spot_beam[s][0] = float(spot.intensity_w_sr);
    spot_beam[s][1] = float(spot.cos_exponent);
  }
  // The tunnel lamps nearest the camera (the view is centimetres wide, so every pixel of it is
  // lit by the same few): the two that bracket it shaded in full, the others as summed diffuse.
  float lamp_pos[2 * kLampsEachSide + 1][3], far_lamp_pos[2 * kLampsEachSide + 1][3];
  int lamp_count = 0, far_lamp_count = 0;
  if (const LampOptions& lamps = gl_->lamps; lamps.spacing_m > 0) {
    const double k0 = std::floor((camera.x() - lamps.first_x_m) / lamps.spacing_m + 0.5);
    for (int k = -kLampsEachSide; k <= kLampsEachSide; ++k) {
      const double x = lamps.first_x_m + (k0 + k) * lamps.spacing_m;
      if (x < 0.0 || x > gl_->scene_length) continue;
      const Eigen::Vector3f p = from_camera({x, lamps.y_m, lamps.z_m});
      const bool near = std::abs(x - camera.x()) < lamps.spacing_m;
      std::copy(p.data(), p.data() + 3, near ? lamp_pos[lamp_count++] : far_lamp_pos[far_lamp_count++]);
    }
  }

  Eigen::Matrix3f R_projector_world = Eigen::Matrix3f::Identity();
  Eigen::Vector3f projector_pos = Eigen::Vector3f::Zero();
  float projector_shape[4] = {};  // pitch, sigma, tan(half fov), peak intensity
  float projector_extra[4] = {};  // zero-order peak intensity, speckle cell, speckle amplitude
  double speckle_cell_m = 0;
  if (lighting.projector) {
    const Projector& pr = *lighting.projector;
    R_projector_world = pr.T_world_projector.linear().transpose().cast<float>();
    projector_pos = from_camera(pr.T_world_projector.translation());
    const float shape[4] = {float(pr.pitch_rad), float(pr.sigma_rad), float(std::tan(pr.half_fov_rad)),
                            float(pr.peakIntensity())};
    std::copy(shape, shape + 4, projector_shape);
    const float extra[4] = {float(pr.zeroOrderPeakIntensity()), float(pr.speckle_cell_m), float(pr.speckle_contrast),
                            0.f};
    std::copy(extra, extra + 4, projector_extra);
    if (pr.speckle_contrast > 0) speckle_cell_m = pr.speckle_cell_m;
  }

  for (size_t i = 0; i < gl_->triangles.spans.size(); ++i) {
    const MaterialSpan& span = gl_->triangles.spans[i];
    const auto [first, last] = gl_->in_view[i];
    if (first >= last) continue;
    const Material& m = gl_->materials[span.material];
    const Program& p = program(span.material, lighting, lamp_count, far_lamp_count, cached[span.material]);
    gl.UseProgram(p.id);
    placement.set(gl, p.R_camera_world, p.camera_chunk, p.camera_local);
    gl.Uniform1f(p.ambient, float(lighting.ambient_irradiance_w_m2));
    const GLsizei spots = GLsizei(lighting.spots.size());
    if (spots > 0) {
      gl.Uniform3fv(p.spot_pos, spots, &spot_pos[0][0]);
      gl.Uniform3fv(p.spot_axis, spots, &spot_axis[0][0]);
      gl.Uniform2fv(p.spot_beam, spots, &spot_beam[0][0]);
    }
    if (lamp_count > 0) gl.Uniform3fv(p.lamp_pos, lamp_count, &lamp_pos[0][0]);
    if (far_lamp_count > 0) gl.Uniform3fv(p.far_lamp_pos, far_lamp_count, &far_lamp_pos[0][0]);
    if (lighting.projector) {
      gl.UniformMatrix3fv(p.sl_R, 1, GL_FALSE, R_projector_world.data());
      gl.Uniform3fv(p.sl_pos, 1, projector_pos.data());
      gl.Uniform4f(p.sl_shape, projector_shape[0], projector_shape[1], projector_shape[2], projector_shape[3]);
      gl.Uniform4f(p.sl_extra, projector_extra[0], projector_extra[1], projector_extra[2], projector_extra[3]);
    }
    // The view's origin (the camera's x) on the surface's texture; a moving surface (water)
    // carries its texture, so what is at u now was at u − v·t (on its centre line; the
    // phases carry the rest, render/water.hpp).
    const double origin_m = camera.x() - m.flow_mps * time_s;
    const auto phases = flowPhases(m, time_s);
    gl.Uniform4f(p.flow_phases, float(phases[0].age_s), float(phases[1].age_s), float(phases[0].weight),
                 float(phases[1].weight));
    gl.Uniform4f(p.flow_shifts, float(phases[0].shift_m.x()), float(phases[0].shift_m.y()),
                 float(phases[1].shift_m.x()), float(phases[1].shift_m.y()));
    const Lattices anchored = lattices(m, speckle_cell_m, origin_m);
    gl.Uniform1iv(p.lattice_cell, kNoiseFields, anchored.cell);
    gl.Uniform1fv(p.lattice_frac, kNoiseFields, anchored.frac);
    gl.Uniform2f(p.phase, float(phaseIn(origin_m, m.tile_size_m)), float(phaseIn(origin_m, m.seam_pitch_m)));
    if (cached[span.material]) {
      const Gl::CacheSlot& c = gl_->caches[span.material];
      const double tau = texelPitch(c.region->bucket);
      // Column i at ring column i mod width: counted from the multiple of the width below i0.
      const int64_t ring_origin = c.region->i0 - ringColumn(c.region->i0, gl_->cache_shape.width);
      gl.BindTexture(GL_TEXTURE_2D, c.filtered);
      gl.Uniform4f(p.cache_map, float(double(ring_origin) * tau - camera.x()), float(c.region->j0 * tau),
                   float(1.0 / tau), 0.f);
    }
    gl.DrawArrays(GL_TRIANGLES, GLint(3 * first), GLsizei(3 * (last - first)));
  }

  readTargets(into, lighting.projector.has_value());
}

std::array<bool, Renderer::kMaxMaterials> Renderer::prepareCaches(const Placement& placement) {
  const GlApi& gl = context_->api();
  context_->makeCurrent();
  if (!gl_->probe_program) {
    gl_->probe_program = link(gl, sceneVertexShader().c_str(), glsl(shaders::kProbe).c_str());
    auto u = [&](const char* name) { return gl.GetUniformLocation(gl_->probe_program, name); };
    gl_->probe_R = u("u_R_camera_world");
    gl_->probe_chunk = u("u_camera_chunk");
    gl_->probe_local = u("u_camera_local");
    gl_->probe_material = u("u_material");
    setProjection(gl, gl_->probe_program, intrinsics_, near_m_, far_m_);
    floatTarget(gl, kProbeSide, kProbeSide, gl_->probe_color, gl_->probe_fbo);
    gl.GenRenderbuffers(1, &gl_->probe_depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, gl_->probe_depth);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, kProbeSide, kProbeSide);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->probe_depth);
    gl_->filter_program = link(gl, glsl(shaders::kFullScreen).c_str(), glsl(shaders::kBoxFilter).c_str());
  }
  // The probe: the same view, 16 × 16 pixels, each its surface coordinates and material.
  gl.BindFramebuffer(GL_FRAMEBUFFER, gl_->probe_fbo);
  gl.DrawBuffers(1, kOutputs);
  gl.Viewport(0, 0, kProbeSide, kProbeSide);
  const float nothing[4] = {0.f, 0.f, 0.f, 0.f};
  gl.ClearBufferfv(GL_COLOR, 0, nothing);
  gl.Clear(GL_DEPTH_BUFFER_BIT);
  gl.BindVertexArray(gl_->vao);
  gl.UseProgram(gl_->probe_program);
  placement.set(gl, gl_->probe_R, gl_->probe_chunk, gl_->probe_local);
  for (size_t i = 0; i < gl_->triangles.spans.size(); ++i) {
    const auto [first, last] = gl_->in_view[i];
    if (first >= last) continue;
    gl.Uniform1f(gl_->probe_material, float(gl_->triangles.spans[i].material));
    gl.DrawArrays(GL_TRIANGLES, GLint(3 * first), GLsizei(3 * (last - first)));
  }
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.ReadPixels(0, 0, kProbeSide, kProbeSide, GL_RGBA, GL_FLOAT, gl_->probe.data());

  std::array<bool, kMaxMaterials> cached{};
  const double render_px = double(intrinsics_.width) / kProbeSide;
  for (size_t m = 0; m < gl_->materials.size(); ++m) {
    if (!cacheable(gl_->materials[m])) continue;
    const auto view = viewFromProbe(gl_->probe.data(), kProbeSide, int(m), placement.position.x(), render_px);
    if (!view) continue;
    Gl::CacheSlot& slot = gl_->caches[m];
    const double v_centre = 0.5 * (view->v_min + view->v_max);
    slot.swing_m = std::max(slot.swing_m, std::abs(v_centre - slot.baked_at_v));
    if (!slot.region || !covers(*slot.region, *view, gl_->cache_shape)) {
      const auto region = regionFor(*view, gl_->cache_shape, slot.region, slot.region ? slot.swing_m : 0.0);
      if (!region) continue;
      const ColumnSpan columns = bakeSpan(slot.region, *region, gl_->cache_shape);
      slot.region = region;
      slot.baked_at_v = v_centre;
      slot.swing_m = 0;
      bake(int(m), columns);
    }
    cached[m] = true;
  }
  return cached;
}

void Renderer::bake(int material, const ColumnSpan& columns) {
  const GlApi& gl = context_->api();
  const Material& m = gl_->materials[material];
  Gl::CacheSlot& c = gl_->caches[material];
  const SurfaceCacheShape& shape = gl_->cache_shape;
  if (!c.fine) {
    floatTarget(gl, shape.width, shape.height, c.fine, c.fbo_fine, GL_REPEAT);
    floatTarget(gl, shape.width, shape.height, c.filtered, c.fbo_filtered, GL_REPEAT);
    c.bake_program = link(gl, glsl(shaders::kFullScreen).c_str(),
                          glsl(shaderDefines(m, Lighting{}, 0, 0, 0.0, false, true) + shaders::kFragment).c_str());
    setMaterialUniforms(gl, c.bake_program, m);
    c.bake_params = gl.GetUniformLocation(c.bake_program, "u_bake");
    c.lattice_cell = gl.GetUniformLocation(c.bake_program, "u_lattice_cell");
    c.lattice_frac = gl.GetUniformLocation(c.bake_program, "u_lattice_frac");
  }
  const int bucket = c.region->bucket, rows = c.region->rows;
  const double tau = texelPitch(bucket), v0 = c.region->j0 * tau;
  // The columns as runs of the ring, each drawn with its own anchor: ring column x of a run
  // that starts at column `first` (ring x0) is column first + x − x0.
  const auto runs = [&](int64_t begin, int64_t end, auto&& draw) {
    while (begin < end) {
      const int x0 = int(ringColumn(begin, shape.width));
      const int n = int(std::min<int64_t>(end - begin, shape.width - x0));
      draw(begin, x0, n);
      begin += n;
    }
  };
  gl.Disable(GL_DEPTH_TEST);
  // The fine grid, its noise band-limited to half a pixel (as a render of twice the
  // resolution would draw it) ...
  gl.BindFramebuffer(GL_FRAMEBUFFER, c.fbo_fine);
  gl.DrawBuffers(1, kOutputs);
  gl.UseProgram(c.bake_program);
  gl.Uniform4f(c.bake_params, float(tau), float(v0), float(0.5 * bucketFootprint(bucket)), 0.f);
  runs(columns.begin, columns.end, [&](int64_t first, int x0, int n) {
    const Lattices anchored = lattices(m, 0.0, double(first - x0) * tau);
    gl.Uniform1iv(c.lattice_cell, kNoiseFields, anchored.cell);
    gl.Uniform1fv(c.lattice_frac, kNoiseFields, anchored.frac);
    gl.Viewport(x0, 0, n, rows);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  });
  // ... then its means over each pixel-sized box, which reach two columns back into what was
  // baked before.
  gl.BindFramebuffer(GL_FRAMEBUFFER, c.fbo_filtered);
  gl.DrawBuffers(1, kOutputs);
  gl.UseProgram(gl_->filter_program);
  gl.BindTexture(GL_TEXTURE_2D, c.fine);
  const int64_t reach = columns.end - columns.begin < shape.width ? 2 : 0;
  runs(columns.begin - reach, columns.end, [&](int64_t, int x0, int n) {
    gl.Viewport(x0, 0, n, rows);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  });
  gl.Enable(GL_DEPTH_TEST);
}

int Renderer::spansDrawn() const {
  return int(std::count_if(gl_->in_view.begin(), gl_->in_view.end(), [](const auto& r) { return r.first < r.second; }));
}

void Renderer::clearAndRead(RenderedView& into) {
  beginFrame(false);
  readTargets(into, false);
}

void Renderer::beginFrame(bool laser_targets) {
  const GlApi& gl = context_->api();
  context_->makeCurrent();
  gl.BindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  gl.DrawBuffers(laser_targets ? 4 : 2, kOutputs);  // the laser's own targets only when it is on
  gl.Viewport(0, 0, intrinsics_.width, intrinsics_.height);
  const float zero[] = {0.f}, clear_depth[] = {float(far_m_)};
  gl.ClearBufferfv(GL_COLOR, 0, zero);
  gl.ClearBufferfv(GL_COLOR, 1, clear_depth);
  if (laser_targets) {
    gl.ClearBufferfv(GL_COLOR, 2, zero);
    gl.ClearBufferfv(GL_COLOR, 3, zero);
  }
  gl.Clear(GL_DEPTH_BUFFER_BIT);
}

void Renderer::readTargets(RenderedView& into, bool laser_targets) {
  const GlApi& gl = context_->api();
  auto read = [&](GLenum attachment, cv::Mat& m) {
    m.create(intrinsics_.height, intrinsics_.width, CV_32F);
    gl.ReadBuffer(attachment);
    gl.ReadPixels(0, 0, intrinsics_.width, intrinsics_.height, GL_RED, GL_FLOAT, m.data);
  };
  read(GL_COLOR_ATTACHMENT0, into.radiance);
  read(GL_COLOR_ATTACHMENT1, into.depth_m);
  if (laser_targets) {
    read(GL_COLOR_ATTACHMENT2, into.laser_irradiance);
    read(GL_COLOR_ATTACHMENT3, into.laser_response);
  } else {
    into.laser_irradiance.release();
    into.laser_response.release();
  }
}

}  // namespace tunnelsim::render
