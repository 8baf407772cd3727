#pragma once
// Draws what a pinhole camera sees of a scene: linear radiance (W·m⁻²·sr⁻¹) and depth, as floats.

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "render/gl_context.hpp"
#include "render/intrinsics.hpp"
#include "render/scene.hpp"
#include "render/surface_cache.hpp"
#include "render/view_probe.hpp"

namespace tunnelsim::render {

/// A point light with a rotationally symmetric beam: I(θ) = intensity · cos^exponent θ.
/// exponent 1 is a bare Lambertian LED; larger values model a reflector or lens.
struct SpotLight {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();  ///< beam centre direction
  double intensity_w_sr = 1.0;                            ///< radiant intensity on the axis
  double cos_exponent = 1.0;
};

enum class PatternKind { DotGrid, Speckle, Lines };

/// A laser pattern projector (structured light): a projective light whose intensity over
/// direction is a pattern of Gaussian dots or lines.
struct Projector {
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();  ///< projects along +z
  PatternKind pattern = PatternKind::DotGrid;
  double pitch_rad = 0.01;      ///< angular spacing of dots or lines
  double sigma_rad = 0.001;     ///< angular 1σ radius of a dot or half-width of a line
  double half_fov_rad = 0.35;   ///< the pattern covers ±this about the axis (square)
  double power_w = 0.005;       ///< optical power in the pattern (camera-equivalent, see below)
  double zero_order_w = 0.0;    ///< power in the undiffracted spot on the axis (same units)
  /// Laser speckle, fixed to the surface: relative std of the light at a render sample, and
  /// the surface cell over which it decorrelates (0: none).
  double speckle_contrast = 0.0;
  double speckle_cell_m = 1e-3;
  /// Peak radiant intensity (W/sr) of one dot or line, from the power spread over the pattern.
  double peakIntensity() const;
  /// Peak radiant intensity (W/sr) of the zero-order spot (a dot of the pattern's σ).
  double zeroOrderPeakIntensity() const;
};

struct Lighting {
  double ambient_irradiance_w_m2 = 0.0;  ///< uniform, on every surface
  std::vector<SpotLight> spots;          ///< at most Renderer::kMaxSpots
  std::optional<Projector> projector{};  ///< structured light, if on
};

/// One rendered view; row 0 is the top of the image.
struct RenderedView {
  cv::Mat radiance;  ///< CV_32F, W·m⁻²·sr⁻¹ leaving the surface towards the camera
  cv::Mat depth_m;   ///< CV_32F, z in the camera frame; `far` where nothing was hit
  /// With the projector on (else empty): the laser's share of `radiance` as the product of
  /// what moves with the module (its irradiance, W/m² on the surface's normal) and what moves
  /// with the surface (the radiance per unit irradiance: BRDF × cos, speckle). Motion blur
  /// must blur only the second.
  cv::Mat laser_irradiance, laser_response;
};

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
  static constexpr int kMaxSpots = 4;
  static constexpr int kMaxMaterials = 16;
  static constexpr int kLampsEachSide = 4;  ///< tunnel lamps drawn on either side of the nearest
  /// 10⁻³ of the far lamps' light, which is under a tenth of a lit floor's: 10⁻⁴ of a pixel,
  /// a hundredth of the 8-bit frame's step.
  static constexpr double kLampFieldTolerance = 1e-3;

  /// Creates its own headless GL context and uploads the scene; throws GlError / SceneError.
  /// `surface_cache`: a static material seen square on is baked into a texture in its own
  /// coordinates as the view passes (render/surface_cache.hpp) and each pixel fetches the
  /// means of its footprint from it, instead of evaluating the noise: what lets one sample per
  /// binned pixel keep the fine texture.
  /// `lamp_field_tolerance`: with the surface cache, the tunnel lamps far enough from the view
  /// that a linear field of their diffuse light errs by at most this share of it are drawn as
  /// one (render/lamp_field.hpp; 0: each per pixel).
  Renderer(const Scene& scene, Intrinsics intrinsics, double near_m = 0.02, double far_m = 500.0,
           GlBackend backend = GlBackend::Auto, bool surface_cache = false,
           double lamp_field_tolerance = kLampFieldTolerance);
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
  std::string description() const { return context_->description(); }
  GlBackend backend() const { return context_->backend(); }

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
  /// What the view sees of each material, for the surface cache: a coarse grid of rays cast on
  /// the CPU. Bakes each material that needs it; returns the materials drawn from a cache.
  std::array<bool, kMaxMaterials> prepareCaches(const Placement& camera);
  /// Bakes `columns` of the material's region (its fine grid, then the box means).
  void bake(int material, const ColumnSpan& columns);
  /// Binds the context and targets and clears them.
  void beginFrame(bool laser_targets);
  void readTargets(RenderedView& into, bool laser_targets);
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Gl> gl_;
  Intrinsics intrinsics_;
  double near_m_, far_m_;
  bool surface_cache_;
  double lamp_field_tolerance_;
};

}  // namespace tunnelsim::render
