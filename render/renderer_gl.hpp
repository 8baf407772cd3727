#pragma once
// The renderer's GL state and the helpers its units share: renderer.cpp draws the frames,
// renderer_gl.cpp builds programs and targets, surface_cache_gl.cpp probes (on the CPU) and bakes the
// surface cache. Private to render/.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "render/gl_context.hpp"
#include "render/gl_workspace.hpp"
#include "render/renderer.hpp"
#include "render/surface_cache.hpp"
#include "render/view_probe.hpp"

namespace tunnelsim::render {

/// A compiled program and the uniform locations it is driven by.
struct Renderer::Program {
  GLuint id = 0;
  GLint R_camera_world, camera_chunk, camera_local, ambient, spot_pos, spot_axis, spot_beam, lamp_pos,
      far_lamp_pos, lamp_field_w, lamp_field_j, lamp_intensity, sl_R, sl_pos, sl_shape, sl_extra, lattice_cell, lattice_frac, phase, flow_phases, flow_shifts,
      cache_map, cache_map_b;
};

/// The colour attachments, in the order the fragment shader's outputs are declared.
inline constexpr GLenum kOutputs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                      GL_COLOR_ATTACHMENT3};

/// A float render target: its texture and the framebuffer that draws into it.
struct FloatTarget {
  GLuint texture = 0, fbo = 0;
};

/// Material, spot count, cosine beams, near and far lamps, lamp field, projector pattern (-1:
/// off), speckle, drawn from a surface cache.
using ProgramKey = std::array<int, 9>;

/// The probe the surface cache reads the view from: this many rays a side.
constexpr int kProbeSide = 16;

/// A surface texture's phases: one for a surface that stays put or moves as one, two for water
/// whose speed varies across it (render/water.hpp), each phase with its own cache.
constexpr int kCachePhases = 2;

/// How far a bake reaches beyond what the view needs: along u the way the view is going, a
/// walk's next quarter metre of floor in one draw rather than a draw every frame; along v a few
/// rows either side, what a carrier's sway or a hover's rocking takes the view across.
constexpr BakeReach kBakeReach{256, 8};
/// Rows a moving surface's region keeps beside the view, at least (a static one: the shape's).
constexpr int kMovingSlack = 128;

/// Vertex positions go to the GPU as a chunk index along x and a float offset within it.
constexpr double kChunkM = 16.0;

struct Chunked {
  int chunk;
  float offset;
};
inline Chunked chunked(double x) {
  const double chunk = std::clamp(std::floor(x / kChunkM), -2e9, 2e9);  // 3·10¹⁰ m either way
  return {int(chunk), float(x - chunk * kChunkM)};
}

/// Where the vertex shader puts the camera (u_camera_chunk, u_camera_local, u_R_camera_world),
/// worked out once a frame for every program that draws it.
struct Renderer::Placement {
  Eigen::Isometry3d pose;  ///< T_world_camera
  Eigen::Vector3d position;
  Chunked x;
  float local[3];
  Eigen::Matrix3f R_camera_world;
  explicit Placement(const Eigen::Isometry3d& T_world_camera)
      : pose(T_world_camera), position(T_world_camera.translation()), x(chunked(position.x())),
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
  std::vector<Eigen::Vector3d> corners;  ///< the vertices' positions, for culling and probing on the CPU
  std::vector<Eigen::Vector2d> surface;  ///< and their surface coordinates, for probing
  std::vector<std::pair<size_t, size_t>> in_view;  ///< per span, this frame's triangles to draw (kept buffer)
  BoundingBox bounds;
  std::vector<Material> materials;
  LampOptions lamps;
  double fog_per_m = 0;  ///< the air's extinction (0: clear, no FOG in the shaders)
  double scene_length = 0;
  std::map<ProgramKey, Program> programs;

  /// A material's surface cache: the fine grid the bake samples and its box means.
  struct CacheSlot {
    std::optional<CacheRegion> region;  ///< where the textures are (none: nothing baked yet)
    CacheArea baked;                     ///< the region's texels whose box means are baked
    double baked_at_v = 0, swing_m = 0;   ///< the view's centre along v at the bake, and how far it strayed since
    Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();  ///< a water phase's lattice patch (render/water.hpp)
    FloatTarget fine, filtered;  ///< the fine grid, and its box means (texture 0: not made yet)
    GLuint bake_program = 0;
    GLint bake_params = -1, lattice_cell = -1, lattice_frac = -1;
  };
  std::array<std::array<CacheSlot, kCachePhases>, kMaxMaterials> caches;  ///< per material and phase
  SurfaceCacheShape cache_shape;
  GLuint filter_program = 0;
  std::array<float, 4 * kProbeSide * kProbeSide> probe{};  ///< what the view sees (render/view_probe.hpp)
  std::array<float, 4 * kProbeSide * kProbeSide> phase_probe{};  ///< the same in a moving texture's phase
  ProbedPoints probed;  ///< and where it lies
};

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
Lattices lattices(const Material& m, double speckle_cell_m, double origin_m);
/// Where `origin_m` falls within a period (0: no period).
double phaseIn(double origin_m, double period_m);

/// Every spot a cos¹ beam (a bare LED die).
bool cosineBeams(const Lighting& lighting);
/// The projector is on and its light speckles.
bool laserSpeckle(const Lighting& lighting);
/// The projector's pattern, -1 when it is off.
int projectorPattern(const Lighting& lighting);
/// The specialisation of the fragment shader for one material under one set of lights.
std::string shaderDefines(const Material& m, const Lighting& lighting, LampCounts lamps, double fog_per_m,
                          bool cached = false, bool bake = false);
/// The material's own uniforms (what the fragment shader reads as u_m0 … u_m7, u_flow).
void setMaterialUniforms(const GlApi& gl, GLuint program, const Material& m);
/// A program from its two shaders' sources; throws GlError with the compiler's log.
GLuint linkProgram(const GlApi& gl, const char* vertex, const char* fragment);
/// A GLSL 3.30 source from its body.
std::string glsl(const std::string& body);
/// The vertex shader of a scene-drawing program, specialised as its fragment shader is.
std::string sceneVertexShader(const std::string& defines);
/// The camera's intrinsics and depth range (u_intrinsics, u_size, u_near_far) of a program.
void setProjection(const GlApi& gl, GLuint program, const Intrinsics& k, double near_m, double far_m);
/// A material worth a surface cache: it has noise to bake (a moving one in its texture's own
/// coordinates, where the texture stays put).
bool cacheable(const Material& m);
/// A float texture of `width` × `height` texels, filtered bilinearly, with a framebuffer
/// drawing into it.
void floatTarget(const GlApi& gl, int width, int height, GLuint& texture, GLuint& fbo,
                 GLint wrap_s = GL_CLAMP_TO_EDGE);


/// The context and the programs and targets its renderers have made. A renderer acquires what
/// it draws with and releases it all when it goes. A program acquired again is in the state a
/// fresh link leaves (its uniforms all 0); a target acquired again holds what was drawn into it
/// last, which no renderer reads: a surface cache samples only the columns it baked itself. So
/// a run draws the same frames whatever was drawn before it (GlWorkspace tests).
struct GlWorkspace::Shared {
  explicit Shared(GlBackend backend);
  ~Shared();
  const GlApi& api() const { return context->api(); }
  /// A program of these sources: a released one, reset, or one linked now.
  GLuint acquireProgram(const std::string& vertex, const std::string& fragment);
  void releaseProgram(GLuint program);
  /// A float target of that size and wrap: a released one as it was left, or one made now.
  FloatTarget acquireTarget(int width, int height, GLint wrap_s);
  void releaseTarget(int width, int height, GLint wrap_s, FloatTarget target);

  std::unique_ptr<GlContext> context;
  bool drawing = false;  ///< a renderer holds the workspace
  int programs_linked = 0, targets_made = 0;

 private:
  using Sources = std::pair<std::string, std::string>;
  using TargetShape = std::tuple<int, int, GLint>;
  std::map<Sources, std::vector<GLuint>> spare_programs_;
  std::map<GLuint, Sources> program_sources_;
  std::map<TargetShape, std::vector<FloatTarget>> spare_targets_;
  std::vector<FloatTarget> all_targets_;
};

}  // namespace tunnelsim::render
