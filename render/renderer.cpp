#include "render/renderer.hpp"

#include <fmt/format.h>

#include "render/lamp_field.hpp"
#include "render/renderer_gl.hpp"
#include "render/shaders.hpp"
#include "render/view_culling.hpp"
#include "render/water.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace tunnelsim::render {

std::string Renderer::description() const { return workspace_->context->description(); }

GlBackend Renderer::backend() const { return workspace_->context->backend(); }

Renderer::Program& Renderer::program(int material, const Lighting& lighting, LampCounts lamps, bool cached) {
  const GlApi& gl = workspace_->context->api();
  const Material& m = gl_->materials[material];
  if (gl_->lamps.intensity_w_sr <= 0) lamps = {};
  // What the specialisation depends on beyond the material (no strings: this runs every frame).
  const ProgramKey key{material,
                       int(lighting.spots.size()),
                       int(cosineBeams(lighting)),
                       lamps.near,
                       lamps.far,
                       int(lamps.field),
                       projectorPattern(lighting),
                       int(laserSpeckle(lighting)),
                       int(cached)};
  auto it = gl_->programs.find(key);
  if (it != gl_->programs.end()) return it->second;
  const std::string defines = shaderDefines(m, lighting, lamps, gl_->fog_per_m, cached);

  Program p;
  p.id = workspace_->acquireProgram(sceneVertexShader(defines), glsl(defines + shaders::kFragment));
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
  p.lamp_field_w = u("u_lamp_field_w");
  p.lamp_field_j = u("u_lamp_field_j");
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
  p.cache_map_b = u("u_cache_map_b");

  setMaterialUniforms(gl, p.id, m);
  // A cache's texture units: 0, and 1 for water's second phase (-1 locations when not cached:
  // ignored).
  gl.Uniform1i(u("u_cache"), 0);
  gl.Uniform1i(u("u_cache_b"), 1);
  gl.Uniform1f(p.lamp_intensity, float(gl_->lamps.intensity_w_sr));
  gl.Uniform1f(u("u_fog"), float(gl_->fog_per_m));
  setProjection(gl, p.id, intrinsics_, near_m_, far_m_);
  return gl_->programs.emplace(key, p).first->second;
}

Renderer::Renderer(const Scene& scene, Intrinsics intrinsics, double near_m, double far_m, GlBackend backend,
                   bool surface_cache, double lamp_field_tolerance, GlWorkspace* workspace)
    : own_workspace_(workspace ? nullptr : std::make_unique<GlWorkspace>(backend)),
      workspace_(&(workspace ? *workspace : *own_workspace_).shared()), gl_(std::make_unique<Gl>()),
      intrinsics_(intrinsics), near_m_(near_m), far_m_(far_m), surface_cache_(surface_cache),
      lamp_field_tolerance_(lamp_field_tolerance) {
  if (workspace_->drawing) throw GlError("Renderer: its GL workspace is drawing for another renderer");
  workspace_->drawing = true;
  workspace_->context->makeCurrent();
  const GlApi& gl = workspace_->context->api();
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
  gl_->surface.reserve(scene.vertices().size());
  for (const Vertex& v : scene.vertices()) {
    gl_->corners.push_back(v.p_world);
    gl_->surface.push_back(v.surface_m);
  }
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

  // Four single-channel float targets (radiance, depth, and the laser's irradiance and the
  // surface's response to it, for the motion blur), read back without any repacking.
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
  const GlApi& gl = workspace_->context->api();
  workspace_->context->makeCurrent();
  // Programs and cache targets go back to the workspace for the next renderer.
  for (auto& [key, p] : gl_->programs) workspace_->releaseProgram(p.id);
  const SurfaceCacheShape& shape = gl_->cache_shape;
  for (auto& phases : gl_->caches) {
    for (Gl::CacheSlot& c : phases) {
      if (c.bake_program) workspace_->releaseProgram(c.bake_program);
      for (const FloatTarget& t : {c.fine, c.filtered}) {
        if (t.texture) workspace_->releaseTarget(shape.width, shape.height, GL_REPEAT, t);
      }
    }
  }
  if (gl_->filter_program) workspace_->releaseProgram(gl_->filter_program);
  gl.DeleteFramebuffers(1, &gl_->fbo);
  gl.DeleteRenderbuffers(1, &gl_->depth);
  gl.DeleteTextures(1, &gl_->radiance);
  gl.DeleteTextures(1, &gl_->depth_out);
  gl.DeleteTextures(1, &gl_->laser_irradiance);
  gl.DeleteTextures(1, &gl_->laser_response);
  gl.DeleteBuffers(1, &gl_->vbo);
  gl.DeleteVertexArrays(1, &gl_->vao);
  workspace_->drawing = false;
}

/// A frame's lights relative to the camera, packed as the shaders take them.
struct Renderer::FrameLights {
  float ambient = 0;
  int spots = 0;
  float spot_pos[kMaxSpots][3], spot_axis[kMaxSpots][3], spot_beam[kMaxSpots][2];
  LampCounts lamps;
  float lamp_pos[2 * kLampsEachSide + 1][3], far_lamp_pos[2 * kLampsEachSide + 1][3];
  Eigen::Vector3f lamp_field_w = Eigen::Vector3f::Zero();
  Eigen::Matrix3f lamp_field_j = Eigen::Matrix3f::Zero();
  bool projector = false;
  Eigen::Matrix3f R_projector_world = Eigen::Matrix3f::Identity();
  Eigen::Vector3f projector_pos = Eigen::Vector3f::Zero();
  float projector_shape[4] = {};  // pitch, sigma, tan(half fov), peak intensity
  float projector_extra[4] = {};  // zero-order peak intensity, speckle cell, speckle amplitude
  double speckle_cell_m = 0;

  void packSpots(const std::vector<SpotLight>& all, const Eigen::Vector3d& camera);
  void packProjector(const Projector& pr, const Eigen::Vector3d& camera);
};

RenderedView Renderer::render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, double time_s) {
  RenderedView view;
  render(T_world_camera, lighting, view, time_s);
  return view;
}

void Renderer::render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, RenderedView& into,
                      double time_s) {
  const GlApi& gl = workspace_->context->api();
  if (lighting.spots.size() > kMaxSpots) {
    throw SceneError(fmt::format("Renderer: at most {} spot lights", kMaxSpots));
  }
  // Everything is placed relative to the camera, in double precision here.
  const Placement placement(T_world_camera);
  cull(T_world_camera);
  std::array<bool, kMaxMaterials> cached{};
  if (surface_cache_) cached = prepareCaches(placement, time_s);
  beginFrame(lighting.projector.has_value());
  gl.BindVertexArray(gl_->vao);
  const FrameLights lights = frameLights(lighting, placement.position, surface_cache_ ? &gl_->probed : nullptr);
  for (size_t i = 0; i < gl_->triangles.spans.size(); ++i) {
    const auto [first, last] = gl_->in_view[i];
    if (first >= last) continue;
    const int material = gl_->triangles.spans[i].material;
    const Program& p = program(material, lighting, lights.lamps, cached[material]);
    gl.UseProgram(p.id);
    placement.set(gl, p.R_camera_world, p.camera_chunk, p.camera_local);
    setLights(p, lights);
    setSurface(p, material, placement.position.x(), time_s, lights.speckle_cell_m, cached[material]);
    gl.DrawArrays(GL_TRIANGLES, GLint(3 * first), GLsizei(3 * (last - first)));
  }
  readTargets(into, lighting.projector.has_value());
}

void Renderer::cull(const Eigen::Isometry3d& T_world_camera) {
  const auto [view_x0, view_x1] = xSpanInView(T_world_camera, intrinsics_, far_m_, gl_->bounds);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  gl_->in_view.resize(gl_->triangles.spans.size());
  for (size_t i = 0; i < gl_->triangles.spans.size(); ++i) {
    const auto range = gl_->triangles.along(gl_->triangles.spans[i], view_x0, view_x1);
    const bool seen = anyInView(gl_->corners, range.first, range.second, T_camera_world, intrinsics_, near_m_, far_m_);
    gl_->in_view[i] = seen ? range : std::pair<size_t, size_t>{0, 0};
  }
}

namespace {
/// A world point relative to the camera, as the shaders take it.
Eigen::Vector3f fromCamera(const Eigen::Vector3d& p, const Eigen::Vector3d& camera) {
  return Eigen::Vector3f((p - camera).cast<float>());
}
}  // namespace

void Renderer::FrameLights::packSpots(const std::vector<SpotLight>& all, const Eigen::Vector3d& camera) {
  spots = int(all.size());
  for (int s = 0; s < spots; ++s) {
    const SpotLight& spot = all[s];
    const Eigen::Vector3f p = fromCamera(spot.p_world, camera), axis = spot.axis_world.normalized().cast<float>();
    std::copy(p.data(), p.data() + 3, spot_pos[s]);
    std::copy(axis.data(), axis.data() + 3, spot_axis[s]);
    spot_beam[s][0] = float(spot.intensity_w_sr);
    spot_beam[s][1] = float(spot.cos_exponent);
  }
}

void Renderer::FrameLights::packProjector(const Projector& pr, const Eigen::Vector3d& camera) {
  projector = true;
  R_projector_world = pr.T_world_projector.linear().transpose().cast<float>();
  projector_pos = fromCamera(pr.T_world_projector.translation(), camera);
  const float shape[4] = {float(pr.pitch_rad), float(pr.sigma_rad), float(std::tan(pr.half_fov_rad)),
                          float(pr.peakIntensity())};
  std::copy(shape, shape + 4, projector_shape);
  const float extra[4] = {float(pr.zeroOrderPeakIntensity()), float(pr.speckle_cell_m), float(pr.speckle_contrast),
                          0.f};
  std::copy(extra, extra + 4, projector_extra);
  if (pr.speckle_contrast > 0) speckle_cell_m = pr.speckle_cell_m;
}

void Renderer::packLamps(FrameLights& f, const Eigen::Vector3d& camera, const ProbedPoints* probed) const {
  // The tunnel lamps nearest the camera (the view is centimetres wide, so every pixel of it is
  // lit by the same few): the two that bracket it shaded in full, the others as summed diffuse,
  // per pixel or, where the probe says the view is small enough beside them, as a linear field.
  // The outermost probe rays sit half a cell inside the image's edge: 1.1 covers the rest.
  const LampOptions& lamps = gl_->lamps;
  if (lamps.spacing_m <= 0) return;
  const bool probe_hit = probed && probed->hits > 0;
  const double view_radius = probe_hit ? 1.1 * probed->radius_m : 0.0;
  LampField field;
  const double k0 = std::floor((camera.x() - lamps.first_x_m) / lamps.spacing_m + 0.5);
  for (int k = -kLampsEachSide; k <= kLampsEachSide; ++k) {
    const double x = lamps.first_x_m + (k0 + k) * lamps.spacing_m;
    if (x < 0.0 || x > gl_->scene_length) continue;
    const Eigen::Vector3d lamp = Eigen::Vector3d(x, lamps.y_m, lamps.z_m) - camera;
    const Eigen::Vector3f p = lamp.cast<float>();
    if (std::abs(x - camera.x()) < lamps.spacing_m) {
      std::copy(p.data(), p.data() + 3, f.lamp_pos[f.lamps.near++]);
    } else if (probe_hit && joinsField((lamp - probed->centroid).norm(), view_radius, lamp_field_tolerance_)) {
      field.add(lamp, probed->centroid);
    } else {
      std::copy(p.data(), p.data() + 3, f.far_lamp_pos[f.lamps.far++]);
    }
  }
  f.lamps.field = field.lamps > 0;
  f.lamp_field_w = field.w.cast<float>();
  f.lamp_field_j = field.jacobian.cast<float>();
}

Renderer::FrameLights Renderer::frameLights(const Lighting& lighting, const Eigen::Vector3d& camera,
                                            const ProbedPoints* probed) const {
  FrameLights f;
  f.ambient = float(lighting.ambient_irradiance_w_m2);
  f.packSpots(lighting.spots, camera);
  packLamps(f, camera, probed);
  if (lighting.projector) f.packProjector(*lighting.projector, camera);
  return f;
}

void Renderer::setLights(const Program& p, const FrameLights& f) const {
  const GlApi& gl = workspace_->context->api();
  gl.Uniform1f(p.ambient, f.ambient);
  if (f.spots > 0) {
    gl.Uniform3fv(p.spot_pos, f.spots, &f.spot_pos[0][0]);
    gl.Uniform3fv(p.spot_axis, f.spots, &f.spot_axis[0][0]);
    gl.Uniform2fv(p.spot_beam, f.spots, &f.spot_beam[0][0]);
  }
  if (f.lamps.near > 0) gl.Uniform3fv(p.lamp_pos, f.lamps.near, &f.lamp_pos[0][0]);
  if (f.lamps.far > 0) gl.Uniform3fv(p.far_lamp_pos, f.lamps.far, &f.far_lamp_pos[0][0]);
  if (f.lamps.field) {
    gl.Uniform3fv(p.lamp_field_w, 1, f.lamp_field_w.data());
    gl.UniformMatrix3fv(p.lamp_field_j, 1, GL_FALSE, f.lamp_field_j.data());  // Eigen's and GLSL's order: columns
  }
  if (f.projector) {
    gl.UniformMatrix3fv(p.sl_R, 1, GL_FALSE, f.R_projector_world.data());
    gl.Uniform3fv(p.sl_pos, 1, f.projector_pos.data());
    const float *shape = f.projector_shape, *extra = f.projector_extra;
    gl.Uniform4f(p.sl_shape, shape[0], shape[1], shape[2], shape[3]);
    gl.Uniform4f(p.sl_extra, extra[0], extra[1], extra[2], extra[3]);
  }
}

void Renderer::setSurface(const Program& p, int material, double camera_x, double time_s, double speckle_cell_m,
                          bool cached) const {
  const GlApi& gl = workspace_->context->api();
  const Material& m = gl_->materials[material];
  // The view's origin (the camera's x) on the surface's texture; a moving surface (water)
  // carries its texture, so what is at u now was at u − v·t (on its centre line; the
  // phases carry the rest, render/water.hpp).
  const double origin_m = camera_x - m.flow_mps * time_s;
  const auto phases = flowPhases(m, time_s);
  gl.Uniform4f(p.flow_phases, float(phases[0].age_s), float(phases[1].age_s), float(phases[0].weight),
               float(phases[1].weight));
  gl.Uniform4f(p.flow_shifts, float(phases[0].shift_m.x()), float(phases[0].shift_m.y()), float(phases[1].shift_m.x()),
               float(phases[1].shift_m.y()));
  const Lattices anchored = lattices(m, speckle_cell_m, origin_m);
  gl.Uniform1iv(p.lattice_cell, kNoiseFields, anchored.cell);
  gl.Uniform1fv(p.lattice_frac, kNoiseFields, anchored.frac);
  gl.Uniform2f(p.phase, float(phaseIn(origin_m, m.tile_size_m)), float(phaseIn(origin_m, m.seam_pitch_m)));
  if (!cached) return;
  bindCache(material, 0, origin_m, 0, p.cache_map);
  if (shears(m)) bindCache(material, 1, origin_m, 1, p.cache_map_b);
}

void Renderer::bindCache(int material, int phase, double origin_m, int unit, GLint map) const {
  const GlApi& gl = workspace_->context->api();
  const Gl::CacheSlot& c = gl_->caches[material][phase];
  const double tau = texelPitch(c.region->bucket);
  // Column i at ring column i mod width: counted from the multiple of the width below i0.
  const int64_t ring_origin = c.region->i0 - ringColumn(c.region->i0, gl_->cache_shape.width);
  gl.ActiveTexture(GL_TEXTURE0 + unit);
  gl.BindTexture(GL_TEXTURE_2D, c.filtered.texture);
  gl.ActiveTexture(GL_TEXTURE0);
  // Texture coordinates of a texture coordinate (u from `origin_m`, where the surface's
  // texture has the camera's x): texel centre (i, j) at (i·τ − origin, j·τ), normalised by the
  // texture's size; along u modulo the ring, which repeats, so that float keeps the fraction
  // of a texel.
  const SurfaceCacheShape& shape = gl_->cache_shape;
  const double su = 1.0 / (tau * shape.width), sv = 1.0 / (tau * shape.height);
  const double u0 = (origin_m - double(ring_origin) * tau) * su + 0.5 / shape.width;
  gl.Uniform4f(map, float(su), float(sv), float(u0 - std::floor(u0)),
               float(-double(c.region->j0) * tau * sv + 0.5 / shape.height));
}

int Renderer::spansDrawn() const {
  return int(std::count_if(gl_->in_view.begin(), gl_->in_view.end(), [](const auto& r) { return r.first < r.second; }));
}

void Renderer::clearAndRead(RenderedView& into) {
  beginFrame(false);
  readTargets(into, false);
}

void Renderer::beginFrame(bool laser_targets) {
  const GlApi& gl = workspace_->context->api();
  workspace_->context->makeCurrent();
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
  const GlApi& gl = workspace_->context->api();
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
