#include "render/scene.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <limits>
#include <csignal>
#include <cstring>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

namespace tunnelsim::render {
namespace {

/// One straight piece of the cross-section in the (y, z) plane, with inward normals at its ends.
struct Section {
  Eigen::Vector2d a, b;
  Eigen::Vector2d normal_a, normal_b;
  std::string material;
  bool submerged = false;  ///< under the water: the lidar's, not the camera's
};

Eigen::Vector2d inwardNormal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  return {-d.y(), d.x()};  // the outline runs counter-clockwise, so the left side is inside
}

void addFlat(std::vector<Section>& out, Eigen::Vector2d a, Eigen::Vector2d b, const std::string& m) {
  const Eigen::Vector2d n = inwardNormal(a, b);
  out.push_back({a, b, n, n, m});
}

/// A circular arc from angle0 to angle1 (counter-clockwise), smooth normals towards the centre.
/// Facets whose middle is within 45° of straight up take the ceiling material, of straight down
/// the floor material, the rest the wall material. A whole circle closes on its first vertex
/// exactly, so no ray slips through a rounding gap at the seam.
void addArc(std::vector<Section>& out, Eigen::Vector2d centre, double radius, double angle0,
            double angle1, int segments, const SurfaceMaterials& m, bool closed = false) {
  for (int i = 0; i < segments; ++i) {
    const double t0 = angle0 + (angle1 - angle0) * i / segments;
    const double t1 = closed && i + 1 == segments ? angle0 : angle0 + (angle1 - angle0) * (i + 1) / segments;
    const Eigen::Vector2d u0(std::cos(t0), std::sin(t0)), u1(std::cos(t1), std::sin(t1));
    const double up = std::sin(0.5 * (t0 + t1));
    const std::string& material = up > M_SQRT1_2 ? m.ceiling : up < -M_SQRT1_2 ? m.floor : m.walls;
    out.push_back({centre + radius * u0, centre + radius * u1, -u0, -u1, material});
  }
}

std::vector<Section> crossSection(const TunnelOptions& t, const SurfaceMaterials& m) {
  const double hw = 0.5 * t.width_m;
  std::vector<Section> out;
  switch (t.shape) {
    case TunnelShape::Rectangular:
      addFlat(out, {-hw, 0}, {hw, 0}, m.floor);
      addFlat(out, {hw, 0}, {hw, t.height_m}, m.walls);
      addFlat(out, {hw, t.height_m}, {-hw, t.height_m}, m.ceiling);
      addFlat(out, {-hw, t.height_m}, {-hw, 0}, m.walls);
      break;
    case TunnelShape::Horseshoe: {
      const double spring = t.height_m - hw;  // height where the arch starts
      if (spring < 0) throw SceneError("horseshoe tunnel: height_m must be at least width_m / 2");
      addFlat(out, {-hw, 0}, {hw, 0}, m.floor);
      if (spring > 0) addFlat(out, {hw, 0}, {hw, spring}, m.walls);
      addArc(out, {0, spring}, hw, 0.0, M_PI, t.arch_segments, m);
      if (spring > 0) addFlat(out, {-hw, spring}, {-hw, 0}, m.walls);
      break;
    }
    case TunnelShape::Circular: {
      const double depth = t.water_depth_m;
      if (depth <= 0) {
        // Turned by half a facet, so that straight down (the floor), up and to either side a
        // ray from the axis meets a facet's middle, not the edge between two.
        const double half_facet = M_PI / (2 * t.arch_segments);
        addArc(out, {0, hw}, hw, -M_PI / 2 - half_facet, 1.5 * M_PI - half_facet, 2 * t.arch_segments, m, true);
        break;
      }
      if (depth >= t.width_m) throw SceneError("circular tunnel: water_depth_m must be below its diameter");
      // The wetted arc under the water is out of sight: the pipe above the water line, closed
      // by the water's flat surface from bank to bank.
      const double level = std::asin((depth - hw) / hw);
      addArc(out, {0, hw}, hw, level, M_PI - level, 2 * t.arch_segments, m);
      const double bank = hw * std::cos(level);
      addFlat(out, {-bank, depth}, {bank, depth}, m.water);
      // The invert under it, which only the lidar's pulse reaches through the water.
      const size_t first = out.size();
      SurfaceMaterials under = m;
      under.floor = under.walls = under.ceiling = m.invert.empty() ? m.floor : m.invert;
      addArc(out, {0, hw}, hw, M_PI - level, 2 * M_PI + level, t.arch_segments, under);
      for (size_t i = first; i < out.size(); ++i) out[i].submerged = true;
      break;
    }
  }
  return out;
}

int materialIndex(const std::string& name, const SceneOptions& options,
                  std::vector<Material>& materials, std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  auto it = options.materials.find(name);
  if (it == options.materials.end()) {
    throw SceneError(fmt::format("scene: material '{}' is not defined under 'materials'", name));
  }
  names.push_back(name);
  materials.push_back(it->second);
  return static_cast<int>(names.size() - 1);
}

/// A mesh face's texture coordinates: the two world axes its normal lies least along.
struct PlanarMap {
  int u, v;
};
PlanarMap planarMap(const Eigen::Vector3f& face_normal) {
  const Eigen::Vector3f a = face_normal.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) return {0, 1};
  if (a.y() >= a.x()) return {0, 2};
  return {1, 2};
}

Eigen::Vector3d at(double x, const Eigen::Vector2d& yz) { return {x, yz.x(), yz.y()}; }

double leastX(const Vertex* t) { return std::min({t[0].p_world.x(), t[1].p_world.x(), t[2].p_world.x()}); }
double mostX(const Vertex* t) { return std::max({t[0].p_world.x(), t[1].p_world.x(), t[2].p_world.x()}); }

/// The triangles regrouped by material and, within one, by their least x.
std::vector<Vertex> sortedAlongTunnel(const std::vector<Vertex>& vertices) {
  std::vector<size_t> order(vertices.size() / 3);
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const int ma = vertices[3 * a].material, mb = vertices[3 * b].material;
    return ma != mb ? ma < mb : leastX(&vertices[3 * a]) < leastX(&vertices[3 * b]);
  });
  std::vector<Vertex> sorted;
  sorted.reserve(3 * order.size());
  for (size_t t : order) sorted.insert(sorted.end(), vertices.begin() + 3 * t, vertices.begin() + 3 * t + 3);
  return sorted;
}

/// Where a ray is inside the box: [t0, t1], empty when t0 > t1.
std::pair<double, double> slabs(const BoundingBox& b, const Eigen::Vector3d& origin, const Eigen::Vector3d& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (origin[a] < b.min[a] || origin[a] > b.max[a]) return {1, 0};
      continue;
    }
    double ta = (b.min[a] - origin[a]) / d[a], tb = (b.max[a] - origin[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return {t0, t1};
}

}  // namespace

Scene::Layer::Layer(const std::vector<Vertex>& unordered) : vertices(sortedAlongTunnel(unordered)) {
  if (vertices.empty()) return;
  bounds = {vertices[0].p_world, vertices[0].p_world};
  for (const Vertex& v : vertices) {
    bounds.min = bounds.min.cwiseMin(v.p_world);
    bounds.max = bounds.max.cwiseMax(v.p_world);
  }
  index.least_x.resize(vertices.size() / 3);
  for (size_t t = 0; t < index.least_x.size(); ++t) {
    const Vertex* tri = &vertices[3 * t];
    index.least_x[t] = leastX(tri);
    if (index.spans.empty() || index.spans.back().material != tri->material) {
      index.spans.push_back({tri->material, t, 0, 0.0});
    }
    MaterialSpan& span = index.spans.back();
    ++span.count;
    span.longest_x_m = std::max(span.longest_x_m, mostX(tri) - index.least_x[t]);
  }
}

Scene::Scene(std::vector<Vertex> vertices, std::vector<Material> materials,
             std::vector<std::string> material_names, double axis_height_m, double length_m,
             LampOptions lamps, FogOptions fog, std::vector<Vertex> submerged)
    : visible_(vertices),
      submerged_(submerged),
      materials_(std::move(materials)),
      material_names_(std::move(material_names)),
      axis_height_m_(axis_height_m),
      length_m_(length_m),
      lamps_(lamps),
      fog_(fog) {}

std::pair<size_t, size_t> TriangleIndex::along(const MaterialSpan& span, double x0, double x1) const {
  const auto begin = least_x.begin() + span.first, end = begin + span.count;
  // A triangle starting before x0 − the longest one's extent ends before x0.
  const auto first = std::lower_bound(begin, end, x0 - span.longest_x_m);
  const auto last = std::upper_bound(first, end, x1);
  return {size_t(first - least_x.begin()), size_t(last - least_x.begin())};
}

std::optional<RayHit> Scene::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  return visible_.raycast(origin, direction);
}

std::optional<RayHit> Scene::raycastSubmerged(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  return submerged_.raycast(origin, direction);
}

std::optional<RayHit> Scene::Layer::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = direction.normalized();
  const auto [t_in, t_out] = slabs(bounds, origin, d);
  if (vertices.empty() || t_in > t_out) return std::nullopt;
  const double xa = origin.x() + t_in * d.x();
  const double xb = std::isfinite(t_out) ? origin.x() + t_out * d.x() : xa;
  std::optional<RayHit> best;
  for (const MaterialSpan& span : index.spans) {
    constexpr double kSlack = 1e-6;  // a hit on a triangle's edge rounds to either side of it
    const auto [first, last] = index.along(span, std::min(xa, xb) - kSlack, std::max(xa, xb) + kSlack);
    for (size_t i = 3 * first; i < 3 * last; i += 3) {
      // Möller–Trumbore ray/triangle intersection.
      const Eigen::Vector3d& v0 = vertices[i].p_world;
      const Eigen::Vector3d e1 = vertices[i + 1].p_world - v0;
      const Eigen::Vector3d e2 = vertices[i + 2].p_world - v0;
      const Eigen::Vector3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector3d s = origin - v0;
      const double u = s.dot(p) / det;
      if (u < 0 || u > 1) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = d.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      const double t = e2.dot(q) / det;
      if (t <= 1e-9 || (best && t >= best->distance_m)) continue;
      Eigen::Vector3d n = e1.cross(e2).normalized();
      if (n.dot(d) > 0) n = -n;
      const Eigen::Vector2d surface =
          (1 - u - v) * vertices[i].surface_m + u * vertices[i + 1].surface_m + v * vertices[i + 2].surface_m;
      best = RayHit{t, n, vertices[i].material, surface};
    }
  }
  return best;
}

Scene makeProceduralTunnel(const SceneOptions& options) {
  const TunnelOptions& t = options.tunnel;
  if (t.width_m <= 0 || t.height_m <= 0 || t.length_m <= 0 || t.segment_m <= 0) {
    throw SceneError("scene.tunnel: width_m, height_m, length_m and segment_m must be positive");
  }
  std::vector<Material> materials;
  std::vector<std::string> names;
  std::vector<Vertex> vertices, submerged;
  const int steps = std::max(1, static_cast<int>(std::ceil(t.length_m / t.segment_m)));
  double around_m = 0;  // arc length along the cross-section outline: the surface's v
  for (const Section& s : crossSection(t, options.surfaces)) {
    const int m = materialIndex(s.material, options, materials, names);
    const Eigen::Vector3f na(0.f, float(s.normal_a.x()), float(s.normal_a.y()));
    const Eigen::Vector3f nb(0.f, float(s.normal_b.x()), float(s.normal_b.y()));
    const double va = around_m, vb = around_m + (s.b - s.a).norm();
    around_m = vb;
    auto vertex = [&](double x, const Eigen::Vector2d& yz, const Eigen::Vector3f& n, double v) {
      return Vertex{at(x, yz), n, m, Eigen::Vector2d(x, v), Eigen::Vector3f::UnitX()};
    };
    for (int k = 0; k < steps; ++k) {
      const double x0 = t.length_m * k / steps, x1 = t.length_m * (k + 1) / steps;
      const Vertex a0 = vertex(x0, s.a, na, va), b0 = vertex(x0, s.b, nb, vb);
      const Vertex a1 = vertex(x1, s.a, na, va), b1 = vertex(x1, s.b, nb, vb);
      std::vector<Vertex>& into = s.submerged ? submerged : vertices;
      into.insert(into.end(), {a0, b0, b1, a0, b1, a1});
    }
  }
  const double axis = t.shape == TunnelShape::Rectangular ? 0.5 * t.height_m
                      : t.shape == TunnelShape::Horseshoe  ? t.height_m - 0.5 * t.width_m
                                                           : 0.5 * t.width_m;
  return Scene(std::move(vertices), std::move(materials), std::move(names), axis, t.length_m, options.lamps,
               options.fog, std::move(submerged));
}

}  // namespace tunnelsim::render

// Set when a sanitizer runtime is linked (the fuzz and sanitizer builds), else null: its death
// callback (libFuzzer's crash report) must not run for the child's expected failures.
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace tunnelsim::render {
namespace {

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices;

/// Imports the file once in a child process first: assimp (Debian's build keeps its
/// assertions) aborts or crashes on some malformed files, and a crash inside it is still ours.
/// A file that kills the child, or keeps it busy past `limit_s`, is rejected here instead of
/// taking the caller down.
void rejectFilesThatCrashTheImporter(const std::string& file, unsigned limit_s) {
  const pid_t child = ::fork();
  if (child < 0) throw SceneError(fmt::format("{}: cannot check mesh: fork: {}", file, std::strerror(errno)));
  if (child == 0) {
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGALRM}) std::signal(sig, SIG_DFL);  // die quietly
    if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
    ::alarm(limit_s);
    Assimp::Importer importer;
    importer.ReadFile(file, kImportFlags);
    ::_exit(0);  // whatever it made of the file, it survived
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  // Killed, stopped by a memory-error checker's own report, or still at it after the limit.
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
    throw SceneError(fmt::format("{}: cannot load mesh: the importer did not finish in {} s (mesh.import_limit_s): "
                                 "a malformed file", file, limit_s));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw SceneError(fmt::format("{}: cannot load mesh: the importer crashed on it ({} {}): a malformed file", file,
                                 WIFSIGNALED(status) ? "signal" : "exit status",
                                 WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status)));
  }
}

}  // namespace

Scene loadMeshScene(const SceneOptions& options) {
  const MeshOptions& mesh = options.mesh;
  rejectFilesThatCrashTheImporter(mesh.file, mesh.import_limit_s);
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(mesh.file, kImportFlags);
  if (!ai || !ai->mRootNode) {
    throw SceneError(fmt::format("{}: cannot load mesh: {}", mesh.file, importer.GetErrorString()));
  }
  std::vector<Material> materials;
  std::vector<std::string> names;
  std::vector<Vertex> vertices;
  double max_x = 0.0;
  for (unsigned mi = 0; mi < ai->mNumMeshes; ++mi) {
    const aiMesh* m = ai->mMeshes[mi];
    const std::string mesh_name = m->mName.C_Str();
    const std::string material_name =
        m->mMaterialIndex < ai->mNumMaterials ? ai->mMaterials[m->mMaterialIndex]->GetName().C_Str() : "";
    std::string ours = mesh.default_material;
    if (auto it = mesh.materials.find(mesh_name); it != mesh.materials.end()) ours = it->second;
    else if (auto it2 = mesh.materials.find(material_name); it2 != mesh.materials.end()) ours = it2->second;
    if (ours.empty()) {
      throw SceneError(fmt::format("{}: mesh '{}' (material '{}') has no entry under mesh.materials "
                                   "and there is no mesh.default_material",
                                   mesh.file, mesh_name, material_name));
    }
    const int index = materialIndex(ours, options, materials, names);
    if (!m->mNormals) throw SceneError(fmt::format("{}: mesh '{}' has no normals", mesh.file, mesh_name));
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m->mNumVertices) {  // a malformed file the importer let through
          throw SceneError(fmt::format("{}: mesh '{}': face {} names vertex {} of {}", mesh.file, mesh_name, f,
                                       face.mIndices[k], m->mNumVertices));
        }
      }
      Eigen::Vector3d corner[3];
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& p = m->mVertices[face.mIndices[k]];
        corner[k] = Eigen::Vector3d(p.x, p.y, p.z);
      }
      const PlanarMap map = planarMap((corner[1] - corner[0]).cross(corner[2] - corner[0]).cast<float>());
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& n = m->mNormals[face.mIndices[k]];
        vertices.push_back({corner[k], Eigen::Vector3f(n.x, n.y, n.z), index,
                            Eigen::Vector2d(corner[k][map.u], corner[k][map.v]),
                            Eigen::Vector3f::Unit(map.u)});
        max_x = std::max(max_x, corner[k].x());
      }
    }
  }
  if (vertices.empty()) throw SceneError(fmt::format("{}: mesh has no triangles", mesh.file));
  return Scene(std::move(vertices), std::move(materials), std::move(names), mesh.axis_height_m, max_x,
               options.lamps, options.fog);
}

Scene buildScene(const SceneOptions& options) {
  return options.mesh.file.empty() ? makeProceduralTunnel(options) : loadMeshScene(options);
}

}  // namespace tunnelsim::render
