#pragma once
// Tunnel geometry and materials: a straight procedural tunnel or a mesh made elsewhere.
// World frame: x along the tunnel axis (the tunnel spans x in [0, length]), z up.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tunnelsim::render {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A procedural surface material, evaluated per fragment in world coordinates so that
/// millimetre detail exists at any distance without a repeating texture.
struct Material {
  double albedo = 0.3;          ///< mean diffuse reflectance (0..1)
  double contrast = 0.3;        ///< relative std of the albedo texture at full resolution
  double grain_m = 0.002;       ///< finest texture wavelength (m)
  int octaves = 6;              ///< texture octaves; each doubles the wavelength
  double relief_m = 0.0;        ///< RMS height of the surface relief (m); shades under grazing light
  double relief_scale_m = 0.004;  ///< wavelength of the relief (m)
  double specular = 0.0;        ///< glaze: specular reflectance at normal incidence (0..1)
  double roughness = 0.3;       ///< glaze roughness (GGX α): small is mirror-like
  double tile_size_m = 0.0;     ///< square tiles of this side (0: no tiles)
  double grout_width_m = 0.003; ///< grout line width between tiles
  double grout_albedo = 0.3;    ///< reflectance of the (matte) grout
  /// Welded sheets (a liner): raised, rounded weld beads along the sheets' edges, every
  /// `seam_pitch_m` along the surface's u and every `seam_pitch_around_m` along its v (0: none).
  double seam_pitch_m = 0.0;
  double seam_pitch_around_m = 0.0;
  double seam_width_m = 0.03;   ///< of the bead
  double seam_height_m = 0.003; ///< of the bead at its crown
  double seam_albedo = 0.5;     ///< the bead's mean reflectance
  double wet_fraction = 0.0;    ///< share of the surface under a water film (0..1)
  double wet_scale_m = 0.3;     ///< size of the wet patches
  double wet_darkening = 0.5;   ///< fraction of the albedo lost under water
  double worn_fraction = 0.0;   ///< share of the surface worn smooth (traffic, cleaning) (0..1)
  double worn_scale_m = 0.5;    ///< size of the worn patches
  double worn_texture = 0.2;    ///< share of the texture contrast and relief left where worn
  /// The surface itself moves along the tunnel axis (+x) at this speed (m/s) on the channel's
  /// centre line: flowing water, whose texture (suspended matter, foam), ripples and patches are
  /// carried with it. Towards the banks it slows to `flow_bank_share` of that at
  /// ±`flow_half_width_m` (render/water.hpp), and where it varies its texture lasts
  /// `flow_renewal_s` before the turbulence renews it.
  double flow_mps = 0.0;
  double flow_bank_share = 1.0;
  double flow_half_width_m = 1.0;
  double flow_renewal_s = 2.0;
  /// Diffuse reflectance at the lidar's 905 nm (−1: the albedo). Water absorbs there
  /// (a ≈ 6.8 /m), so little comes back from under its surface.
  double lidar_reflectance = -1.0;
  /// A surface the lidar's pulse goes into (water): its refractive index (0: opaque) and the
  /// pulse's loss per metre inside it at 905 nm (absorption plus turbidity's scattering).
  double refractive_index = 0.0;
  double attenuation_per_m = 0.0;
  /// Foam floating in patches (carried by a moving surface): matte, bright, opaque to the lidar.
  double foam_fraction = 0.0;       ///< share of the surface under foam (0..1)
  double foam_scale_m = 0.1;        ///< size of the foam patches
  double foam_albedo = 0.6;         ///< visible
  double foam_lidar_reflectance = 0.5;  ///< at 905 nm
};

/// A row of tunnel lamps along the axis: isotropic point lights every `spacing_m`.
struct LampOptions {
  double spacing_m = 0.0;        ///< 0: no lamps
  double first_x_m = 1.0;        ///< position of the first lamp along the tunnel
  double y_m = 0.0;              ///< across the tunnel
  double z_m = 2.7;              ///< height
  double intensity_w_sr = 0.5;   ///< radiant intensity (visible), the same in every direction
};

enum class TunnelShape {
  Rectangular,  ///< flat floor, vertical walls, flat ceiling
  Horseshoe,    ///< flat floor, vertical walls, semicircular arch of radius width/2
  Circular,     ///< a pipe of diameter width (height is ignored): invert, walls, crown
};

/// A straight tunnel along +x; its cross-section is centred on y = 0 with the floor at z = 0.
struct TunnelOptions {
  TunnelShape shape = TunnelShape::Rectangular;  ///< cross-section
  double width_m = 4.0;                          ///< wall to wall
  double height_m = 3.0;                         ///< floor to crown
  double length_m = 70.0;                        ///< along x, from x = 0
  double segment_m = 1.0;                        ///< triangle length along x
  int arch_segments = 24;                        ///< facets of the horseshoe arch
  /// Circular: the used water's depth at the invert (0: dry). Its level is a flat surface
  /// across the pipe, of the `water` material, over the invert below it.
  double water_depth_m = 0.0;
};

/// Which material covers which part of the procedural tunnel.
struct SurfaceMaterials {
  std::string floor = "concrete";    ///< material name of the floor
  std::string walls = "concrete";    ///< material name of both side walls
  std::string ceiling = "concrete";  ///< material name of the ceiling (or arch crown)
  std::string water = "water";       ///< material name of the water's surface (circular, water_depth_m > 0)
  std::string invert{};              ///< the pipe under the water, which only the lidar reaches (empty: floor)
};

/// A mesh loaded through assimp (OBJ, glTF, PLY, ...), in metres, tunnel axis along x.
struct MeshOptions {
  std::string file;                               ///< empty: use the procedural tunnel
  std::map<std::string, std::string> materials;   ///< mesh or material name -> our material
  std::string default_material;                   ///< for names not listed (empty: error)
  double axis_height_m = 1.5;                     ///< height of the tunnel axis (module placement)
  /// A tunnel mesh imports in seconds; an import that runs longer is a malformed file.
  unsigned import_limit_s = 30;
};

/// Humid air: mist or fog that dims light over distance and scatters some of it back (Beer–
/// Lambert extinction, Henyey–Greenstein phase function).
struct FogOptions {
  double extinction_per_m = 0.0;  ///< σ: light lost per metre of path (0: clear air)
  double scattering_albedo = 0.9; ///< share of the loss that is scattering, not absorption
  double asymmetry = 0.85;        ///< g: droplets scatter mostly forward
};

struct SceneOptions {
  TunnelOptions tunnel;                       ///< procedural geometry (when no mesh)
  SurfaceMaterials surfaces;                  ///< procedural surface -> material
  MeshOptions mesh;                           ///< mesh geometry (overrides the procedural one)
  std::map<std::string, Material> materials;  ///< named materials
  double ambient_irradiance_w_m2 = 0.0;       ///< uniform irradiance from distant lamps (W/m²)
  LampOptions lamps;                          ///< tunnel lighting
  FogOptions fog;                             ///< the air
};

/// Positions and surface coordinates are doubles: a sewer is kilometres long, and a float
/// there is half a millimetre coarse, a quarter of what one PX4Flow pixel sees.
struct Vertex {
  Eigen::Vector3d p_world;
  Eigen::Vector3f normal_world;  ///< points into the tunnel (towards the viewer)
  int material = 0;
  /// The surface's own 2-D coordinates (m), where its textures live: along the tunnel axis and
  /// around the cross-section for a procedural tunnel, a planar projection for a mesh.
  Eigen::Vector2d surface_m = Eigen::Vector2d::Zero();
  Eigen::Vector3f tangent_world = Eigen::Vector3f::UnitX();  ///< direction of growing surface_m.x
};

struct RayHit {
  double distance_m;
  Eigen::Vector3d normal_world;
  int material;
  Eigen::Vector2d surface_m;  ///< where on the surface's own coordinates
};

/// Where the scene lies: the box around every vertex.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
};

/// One material's triangles, contiguous in the scene's vertices and in order of their least x,
/// so that the ones overlapping a stretch of tunnel are one contiguous run of them.
struct MaterialSpan {
  int material;
  size_t first;              ///< first triangle
  size_t count;              ///< triangles
  double longest_x_m;        ///< the largest x extent of one of them
};

/// Finds the triangles along a stretch of tunnel without looking at the others: what lets a
/// ray or a frame cost the same in a 60 m tunnel and in a 40 km sewer.
struct TriangleIndex {
  std::vector<MaterialSpan> spans;
  std::vector<double> least_x;  ///< per triangle
  /// The triangles [first, last) of `span` that may overlap x in [x0, x1]: a few more at the
  /// ends, never fewer.
  std::pair<size_t, size_t> along(const MaterialSpan& span, double x0, double x1) const;
};

/// Triangles (three vertices each) and the materials they index, grouped by material and
/// ordered along the tunnel within each.
class Scene {
 public:
  /// `submerged`: surfaces under a transparent one (the invert under the water), which the
  /// lidar's pulse reaches and the camera does not see.
  Scene(std::vector<Vertex> vertices, std::vector<Material> materials,
        std::vector<std::string> material_names, double axis_height_m, double length_m,
        LampOptions lamps = {}, FogOptions fog = {}, std::vector<Vertex> submerged = {});

  const std::vector<Vertex>& vertices() const { return visible_.vertices; }
  const std::vector<Material>& materials() const { return materials_; }
  const std::vector<std::string>& materialNames() const { return material_names_; }
  double axisHeight() const { return axis_height_m_; }
  double length() const { return length_m_; }
  const LampOptions& lamps() const { return lamps_; }
  const FogOptions& fog() const { return fog_; }

  const BoundingBox& bounds() const { return visible_.bounds; }
  const TriangleIndex& index() const { return visible_.index; }

  /// Nearest visible surface along a ray (direction need not be unit length), if any.
  std::optional<RayHit> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  /// Nearest submerged surface along a ray, if any.
  std::optional<RayHit> raycastSubmerged(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

 private:
  /// Triangles, ordered along the tunnel and indexed.
  struct Layer {
    std::vector<Vertex> vertices;
    TriangleIndex index;
    BoundingBox bounds;
    explicit Layer(const std::vector<Vertex>& unordered);
    std::optional<RayHit> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  };
  Layer visible_, submerged_;
  std::vector<Material> materials_;
  std::vector<std::string> material_names_;
  double axis_height_m_;
  double length_m_;
  LampOptions lamps_;
  FogOptions fog_;
};

/// Builds the scene the options describe (procedural or mesh); throws SceneError.
Scene buildScene(const SceneOptions& options);
Scene makeProceduralTunnel(const SceneOptions& options);
Scene loadMeshScene(const SceneOptions& options);

}  // namespace tunnelsim::render
