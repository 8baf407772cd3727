// The surface cache's GL side (render/surface_cache.hpp holds its geometry): what the view
// sees of each material (render/view_probe.hpp) decides what to bake, and the bake of a
// region's columns.

#include <algorithm>

#include "render/renderer_gl.hpp"
#include "render/shaders.hpp"
#include "render/view_probe.hpp"

namespace tunnelsim::render {

std::array<bool, Renderer::kMaxMaterials> Renderer::prepareCaches(const Placement& placement) {
  const GlApi& gl = workspace_->context->api();
  workspace_->context->makeCurrent();
  if (!gl_->filter_program) {
    gl_->filter_program = workspace_->acquireProgram(glsl(shaders::kFullScreen), glsl(shaders::kBoxFilter));
  }
  // The probe: the same view, 16 × 16 rays, each its surface coordinates and material.
  gl_->probed = probeView({gl_->corners, gl_->surface, gl_->triangles.spans, gl_->in_view}, placement.pose, intrinsics_,
                          near_m_, far_m_, kProbeSide, gl_->probe.data());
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
      slot.baked = keptColumns(slot.region, slot.baked, *region, gl_->cache_shape);
      slot.region = region;
      slot.baked_at_v = v_centre;
      slot.swing_m = 0;
    }
    // Only what the view needs, and a stretch ahead: growing both ways takes two steps.
    const ColumnSpan needed = neededColumns(*slot.region, *view, gl_->cache_shape);
    while (const auto step = bakeStep(*slot.region, slot.baked, needed, kBakeLookahead, gl_->cache_shape)) {
      bake(int(m), *step);
      slot.baked = step->baked;
    }
    cached[m] = true;
  }
  return cached;
}

void Renderer::bake(int material, const BakeStep& step) {
  const GlApi& gl = workspace_->context->api();
  const Material& m = gl_->materials[material];
  Gl::CacheSlot& c = gl_->caches[material];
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
  gl.BindFramebuffer(GL_FRAMEBUFFER, c.fine.fbo);
  gl.DrawBuffers(1, kOutputs);
  gl.UseProgram(c.bake_program);
  gl.Uniform4f(c.bake_params, float(tau), float(v0), float(0.5 * bucketFootprint(bucket)), 0.f);
  runs(step.fine.begin, step.fine.end, [&](int64_t first, int x0, int n) {
    const Lattices anchored = lattices(m, 0.0, double(first - x0) * tau);
    gl.Uniform1iv(c.lattice_cell, kNoiseFields, anchored.cell);
    gl.Uniform1fv(c.lattice_frac, kNoiseFields, anchored.frac);
    gl.Viewport(x0, 0, n, rows);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  });
  // ... then its means over each pixel-sized box, each over its own fine column and the one
  // before.
  gl.BindFramebuffer(GL_FRAMEBUFFER, c.filtered.fbo);
  gl.DrawBuffers(1, kOutputs);
  gl.UseProgram(gl_->filter_program);
  gl.BindTexture(GL_TEXTURE_2D, c.fine.texture);
  runs(step.means.begin, step.means.end, [&](int64_t, int x0, int n) {
    gl.Viewport(x0, 0, n, rows);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  });
  gl.Enable(GL_DEPTH_TEST);
}

}  // namespace tunnelsim::render
