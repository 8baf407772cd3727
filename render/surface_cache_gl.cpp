// The surface cache's GL side (render/surface_cache.hpp holds its geometry): what the view
// sees of each material (render/view_probe.hpp) decides what to bake, and the bake of a
// region's columns.

#include <algorithm>

#include "render/renderer_gl.hpp"
#include "render/shaders.hpp"
#include "render/view_probe.hpp"
#include "render/water.hpp"

namespace tunnelsim::render {

namespace {

/// The probe of a moving texture's phase: each cell of `material` with its surface coordinates
/// moved into the phase's texture coordinates (its centre line's motion is the caller's origin;
/// here the phase's patch and the drift of the water off the centre line, slower towards the
/// banks, over the phase's age: render/water.hpp), every other cell as it was.
void phaseProbe(const float* probe, int side, int material, const Material& m, const FlowPhase& phase,
                const Eigen::Isometry3d& T_world_camera, const Intrinsics& k, float* out) {
  const float id = float(material + 1);
  std::copy(probe, probe + 4 * side * side, out);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      float* p = out + 4 * (y * side + x);
      if (p[3] != id) continue;
      const Eigen::Vector2d ray = probeRay(x, y, side, k);
      const double y_m = (T_world_camera * (p[2] * Eigen::Vector3d(ray.x(), ray.y(), 1.0))).y();
      const double drift = (surfaceSpeed(m, y_m) - m.flow_mps) * phase.age_s;
      p[0] = float(p[0] + phase.shift_m.x() - drift);
      p[1] = float(p[1] + phase.shift_m.y());
    }
  }
}

}  // namespace

std::array<bool, Renderer::kMaxMaterials> Renderer::prepareCaches(const Placement& placement, double time_s) {
  workspace_->context->makeCurrent();
  if (!gl_->filter_program) {
    gl_->filter_program = workspace_->acquireProgram(glsl(shaders::kFullScreen), glsl(shaders::kBoxFilter));
  }
  // The probe: the same view, 16 × 16 rays, each its surface coordinates and material.
  gl_->probed = probeView({gl_->corners, gl_->surface, gl_->triangles.spans, gl_->in_view}, placement.pose, intrinsics_,
                          near_m_, far_m_, kProbeSide, gl_->probe.data());
  std::array<bool, kMaxMaterials> cached{};
  for (size_t m = 0; m < gl_->materials.size(); ++m) {
    const Material& material = gl_->materials[m];
    if (!cacheable(material)) continue;
    // A moving surface's texture stays put in its own coordinates: u less its centre line's
    // travel; water that shears is two phases of it, each cached apart.
    const double origin_m = placement.position.x() - material.flow_mps * time_s;
    if (!shears(material)) {
      cached[m] = prepareCache(int(m), 0, gl_->probe.data(), origin_m);
      continue;
    }
    const auto phases = flowPhases(material, time_s);
    cached[m] = true;
    for (int k = 0; k < kCachePhases && cached[m]; ++k) {
      // A renewed phase shows another patch of the lattice: its cache starts afresh.
      Gl::CacheSlot& slot = gl_->caches[m][k];
      if (slot.region && slot.shift_m != phases[k].shift_m) slot.region.reset();
      slot.shift_m = phases[k].shift_m;
      phaseProbe(gl_->probe.data(), kProbeSide, int(m), material, phases[k], placement.pose, intrinsics_,
                 gl_->phase_probe.data());
      cached[m] = prepareCache(int(m), k, gl_->phase_probe.data(), origin_m);
    }
  }
  return cached;
}

bool Renderer::prepareCache(int material, int phase, const float* probe, double origin_m) {
  const double render_px = double(intrinsics_.width) / kProbeSide;
  const auto view = viewFromProbe(probe, kProbeSide, material, origin_m, render_px);
  if (!view) return false;
  Gl::CacheSlot& slot = gl_->caches[material][phase];
  const double v_centre = 0.5 * (view->v_min + view->v_max);
  // A fresh (or renewed) region starts from the view; how far the view strays across the
  // surface is the carrier's, and stays learnt across a water phase's renewals.
  if (!slot.region) slot.baked_at_v = v_centre;
  slot.swing_m = std::max(slot.swing_m, std::abs(v_centre - slot.baked_at_v));
  // Water's texture is seen drifting across the view as the carrier wanders over it: its
  // regions keep more rows beside the view (only those a view needs are ever baked).
  SurfaceCacheShape shape = gl_->cache_shape;
  if (gl_->materials[material].flow_mps != 0) shape.slack = kMovingSlack;
  if (!slot.region || !covers(*slot.region, *view, shape)) {
    const auto region = regionFor(*view, shape, slot.region, slot.region ? slot.swing_m : 0.0);
    if (!region) return false;
    slot.baked = keptArea(slot.region, slot.baked, *region, gl_->cache_shape);
    slot.region = region;
    slot.baked_at_v = v_centre;
    slot.swing_m = 0;
  }
  // Only what the view needs, and a stretch ahead: growing more than one way takes more steps.
  const CacheArea needed = neededArea(*slot.region, *view, gl_->cache_shape);
  while (const auto step = bakeStep(*slot.region, slot.baked, needed, kBakeReach, gl_->cache_shape)) {
    bake(material, phase, *step);
    slot.baked = step->baked;
  }
  return true;
}

void Renderer::bake(int material, int phase, const BakeStep& step) {
  const GlApi& gl = workspace_->context->api();
  const Material& m = gl_->materials[material];
  Gl::CacheSlot& c = gl_->caches[material][phase];
  const SurfaceCacheShape& shape = gl_->cache_shape;
  if (!c.fine.texture) {
    c.fine = workspace_->acquireTarget(shape.width, shape.height, GL_REPEAT);
    c.filtered = workspace_->acquireTarget(shape.width, shape.height, GL_REPEAT);
    c.bake_program = workspace_->acquireProgram(
        glsl(shaders::kFullScreen), glsl(shaderDefines(m, Lighting{}, {}, 0.0, false, true) + shaders::kFragment));
    setMaterialUniforms(gl, c.bake_program, m);
    c.bake_params = gl.GetUniformLocation(c.bake_program, "u_bake");
    c.lattice_cell = gl.GetUniformLocation(c.bake_program, "u_lattice_cell");
    c.lattice_frac = gl.GetUniformLocation(c.bake_program, "u_lattice_frac");
  }
  const int bucket = c.region->bucket;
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
  gl.BindFramebuffer(GL_FRAMEBUFFER, c.fine.fbo);
  gl.DrawBuffers(1, kOutputs);
  gl.UseProgram(c.bake_program);
  gl.Uniform4f(c.bake_params, float(tau), float(v0), float(0.5 * bucketFootprint(bucket)), 0.f);
  // A row of the fine grid below the region's (its box means' reach) is the texture's edge.
  const RowSpan fine_rows{std::max<int64_t>(step.fine.rows.begin, 0), step.fine.rows.end};
  runs(step.fine.columns.begin, step.fine.columns.end, [&](int64_t first, int x0, int n) {
    const Lattices anchored = lattices(m, 0.0, double(first - x0) * tau);
    gl.Uniform1iv(c.lattice_cell, kNoiseFields, anchored.cell);
    gl.Uniform1fv(c.lattice_frac, kNoiseFields, anchored.frac);
    gl.Viewport(x0, GLint(fine_rows.begin), n, GLsizei(fine_rows.end - fine_rows.begin));
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  });
  // ... then its means over each pixel-sized box, each over its own fine column and the one
  // before.
  gl.UseProgram(gl_->filter_program);
  const auto filter = [&](const FloatTarget& from, const FloatTarget& into) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, into.fbo);
    gl.DrawBuffers(1, kOutputs);
    gl.BindTexture(GL_TEXTURE_2D, from.texture);
    runs(step.means.columns.begin, step.means.columns.end, [&](int64_t, int x0, int n) {
      gl.Viewport(x0, GLint(step.means.rows.begin), n, GLsizei(step.means.rows.end - step.means.rows.begin));
      gl.DrawArrays(GL_TRIANGLES, 0, 3);
    });
  };
  filter(c.fine, c.filtered);
  gl.Enable(GL_DEPTH_TEST);
}

}  // namespace tunnelsim::render
