#pragma once
// Draws what a pinhole camera sees of a scene: linear radiance (W·m⁻²·sr⁻¹) and depth, as floats.

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "render/gl_backend.hpp"
#include "render/gl_workspace.hpp"
#include "render/intrinsics.hpp"
#include "render/lighting.hpp"
#include "render/rendered_view.hpp"
#include "render/scene.hpp"
#include "render/surface_cache.hpp"
#include "render/view_probe.hpp"

namespace tunnelsim::render {

/// The tunnel lamps a frame shades: `near` in full, `far` as diffuse light per pixel, and the
/// rest as one linear `field` of diffuse light over the view.
struct LampCounts {
  int near = 0, far = 0;
  bool field = false;
};

/// Draws each material with a shader program specialised to it and to the lights that are on
/// (compiled on first use, then kept), into float targets read straight into the view's images.
class Renderer {
 public:
  static constexpr int kMaxSpots = render::kMaxSpots;
  static constexpr int kMaxMaterials = 16;
  static constexpr int kLampsEachSide = 4;  ///< tunnel lamps drawn on either side of the nearest
  /// 10⁻³ of the far lamps' light, which is under a tenth of a lit floor's: 10⁻⁴ of a pixel,
  /// a hundredth of the 8-bit frame's step.
  static constexpr double kLampFieldTolerance = 1e-3;

  /// Creates its own headless GL context and uploads the scene; throws GlError / SceneError.
  /// `surface_cache`: each material (flat or curved, seen square on or obliquely; moving water
  /// in its own frame) is baked into a texture in its own coordinates as the view passes (render/surface_cache.hpp) and each pixel fetches the
  /// means of its footprint from it, instead of evaluating the noise: what lets one sample per
  /// binned pixel keep the fine texture.
  /// `lamp_field_tolerance`: with the surface cache, the tunnel lamps far enough from the view
  /// that a linear field of their diffuse light errs by at most this share of it are drawn as
  /// one (render/lamp_field.hpp; 0: each per pixel).
  /// `workspace`: draw with its context and keep what is compiled and allocated there for the
  /// next renderer (one renderer at a time; it must outlive this one); none: a context of its
  /// own, on `backend`.
  Renderer(const Scene& scene, Intrinsics intrinsics, double near_m = 0.02, double far_m = 500.0,
           GlBackend backend = GlBackend::Auto, bool surface_cache = false,
           double lamp_field_tolerance = kLampFieldTolerance, GlWorkspace* workspace = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws into `into`, reusing its images when they already have the right size (no
  /// allocation from frame to frame). `time_s` places the surfaces that move (water).
  void render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, RenderedView& into,
              double time_s = 0.0);
  RenderedView render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting, double time_s = 0.0);
  /// Clears the targets and reads them back, drawing nothing: the floor a frame cannot beat.
  void clearAndRead(RenderedView& into);
  const Intrinsics& intrinsics() const { return intrinsics_; }
  /// Material spans the last frame drew: those wholly outside the view are culled on the CPU.
  int spansDrawn() const;
  /// Backend, GL_RENDERER and GL_VERSION, for logs and bug reports.
  std::string description() const;
  GlBackend backend() const;

 private:
  struct Gl;
  struct Program;
  struct Placement;
  struct FrameLights;
  Program& program(int material, const Lighting& lighting, LampCounts lamps, bool cached);
  /// Marks the triangles of each material span the view can see (gl_->in_view).
  void cull(const Eigen::Isometry3d& T_world_camera);
  /// `probed`: where the view lies, when the surface cache probed it (else null).
  FrameLights frameLights(const Lighting& lighting, const Eigen::Vector3d& camera, const ProbedPoints* probed) const;
  /// The tunnel lamps about the camera, each shaded in full, per pixel or in the linear field.
  void packLamps(FrameLights& f, const Eigen::Vector3d& camera, const ProbedPoints* probed) const;
  void setLights(const Program& p, const FrameLights& lights) const;
  /// The material's placement on its surface at the camera's x, and its cache when drawn from one.
  void setSurface(const Program& p, int material, double camera_x, double time_s, double speckle_cell_m,
                  bool cached) const;
  /// Binds a phase's cache to a texture unit and sets its map (u_cache_map: a texture
  /// coordinate, u from `origin_m`, to the cache's).
  void bindCache(int material, int phase, double origin_m, int unit, int map) const;
  /// What the view sees of each material, for the surface cache: a coarse grid of rays cast on
  /// the CPU. Bakes each material that needs it; returns the materials drawn from a cache.
  std::array<bool, kMaxMaterials> prepareCaches(const Placement& camera, double time_s);
  /// Keeps one phase's cache of a material on what the view sees of it (`probe`, in the phase's
  /// texture coordinates, u from `origin_m`); false when the view is one it cannot serve.
  bool prepareCache(int material, int phase, const float* probe, double origin_m);
  /// Bakes a step of the material's region in one phase (its fine grid, then the box means).
  void bake(int material, int phase, const BakeStep& step);
  /// Binds the context and targets and clears them.
  void beginFrame(bool laser_targets);
  void readTargets(RenderedView& into, bool laser_targets);
  std::unique_ptr<GlWorkspace> own_workspace_;  ///< when none was given
  GlWorkspace::Shared* workspace_;
  std::unique_ptr<Gl> gl_;
  Intrinsics intrinsics_;
  double near_m_, far_m_;
  bool surface_cache_;
  double lamp_field_tolerance_;
};

}  // namespace tunnelsim::render
