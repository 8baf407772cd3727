// The scene's keys: the tunnel, its surfaces and materials, its lamps, the air.

#include "sim/config/keys.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tunnelsim::render {
void bind(sim::Binder& b, Material& m) {
  b.doc("mean diffuse reflectance (0..1)").field("albedo", m.albedo, sim::Bounds::between(0, 1));
  b.doc("relative std of the albedo texture at full resolution").field("contrast", m.contrast, sim::Bounds::between(0, 5));
  b.doc("finest texture wavelength (m)").field("grain_m", m.grain_m, sim::Bounds::positive());
  b.doc("texture octaves; each doubles the wavelength").field("octaves", m.octaves, sim::Bounds::between(1, 16));
  b.doc("RMS height of the surface relief (m); shades under grazing light").field("relief_m", m.relief_m, sim::Bounds::atLeast(0));
  b.doc("wavelength of the relief (m)").field("relief_scale_m", m.relief_scale_m, sim::Bounds::positive());
  b.doc("glaze: specular reflectance at normal incidence (0..1)").field("specular", m.specular, sim::Bounds::between(0, 1));
  b.doc("glaze roughness (GGX α): small is mirror-like").field("roughness", m.roughness, sim::Bounds::between(0.01, 1));
  b.doc("square tiles of this side (0: no tiles)").field("tile_size_m", m.tile_size_m, sim::Bounds::atLeast(0));
  b.doc("grout line width between tiles").field("grout_width_m", m.grout_width_m, sim::Bounds::atLeast(0));
  b.doc("reflectance of the (matte) grout").field("grout_albedo", m.grout_albedo, sim::Bounds::between(0, 1));
  b.doc("Welded sheets (a liner): raised, rounded weld beads along the sheets' edges, every `seam_pitch_m` along the surface's u and every `seam_pitch_around_m` along its v (0: none).").field("seam_pitch_m", m.seam_pitch_m, sim::Bounds::atLeast(0));
  b.doc("weld seams every this far along the surface's v, around a pipe (0: none)").field("seam_pitch_around_m", m.seam_pitch_around_m, sim::Bounds::atLeast(0));
  b.doc("of the bead").field("seam_width_m", m.seam_width_m, sim::Bounds::positive());
  b.doc("of the bead at its crown").field("seam_height_m", m.seam_height_m, sim::Bounds::atLeast(0));
  b.doc("the bead's mean reflectance").field("seam_albedo", m.seam_albedo, sim::Bounds::between(0, 1));
  b.doc("share of the surface under a water film (0..1)").field("wet_fraction", m.wet_fraction, sim::Bounds::between(0, 1));
  b.doc("size of the wet patches").field("wet_scale_m", m.wet_scale_m, sim::Bounds::positive());
  b.doc("fraction of the albedo lost under water").field("wet_darkening", m.wet_darkening, sim::Bounds::between(0, 1));
  b.doc("share of the surface worn smooth (traffic, cleaning) (0..1)").field("worn_fraction", m.worn_fraction, sim::Bounds::between(0, 1));
  b.doc("size of the worn patches").field("worn_scale_m", m.worn_scale_m, sim::Bounds::positive());
  b.doc("share of the texture contrast and relief left where worn").field("worn_texture", m.worn_texture, sim::Bounds::between(0, 1));
  b.doc("The surface itself moves along the tunnel axis (+x) at this speed (m/s) on the channel's centre line: flowing water, whose texture (suspended matter, foam), ripples and patches are carried with it. Towards the banks it slows to `flow_bank_share` of that at ±`flow_half_width_m` (render/water.hpp), and where it varies its texture lasts `flow_renewal_s` before the turbulence renews it.").field("flow_mps", m.flow_mps, sim::Bounds::between(-20, 20));
  b.doc("the water's speed at its banks, as a share of its speed on the centre line").field("flow_bank_share", m.flow_bank_share, sim::Bounds::between(0, 1));
  b.doc("how far either side of the centre line the water slows to its bank share").field("flow_half_width_m", m.flow_half_width_m, sim::Bounds::between(0.01, 1000));
  b.doc("how long the water's texture lasts where the flow varies, before the turbulence renews it").field("flow_renewal_s", m.flow_renewal_s, sim::Bounds::between(0.01, 1000));
  b.doc("Diffuse reflectance at the lidar's 905 nm (−1: the albedo). Water absorbs there (a ≈ 6.8 /m), so little comes back from under its surface.").field("lidar_reflectance", m.lidar_reflectance, sim::Bounds::between(-1, 1));
  b.doc("A surface the lidar's pulse goes into (water): its refractive index (0: opaque) and the pulse's loss per metre inside it at 905 nm (absorption plus turbidity's scattering).").field("refractive_index", m.refractive_index, sim::Bounds::between(0, 3));
  b.doc("the pulse's loss per metre inside the surface (turbid water), for an echo from what lies beneath").field("attenuation_per_m", m.attenuation_per_m, sim::Bounds::between(0, 1e4));
  b.doc("share of the surface under foam (0..1)").field("foam_fraction", m.foam_fraction, sim::Bounds::between(0, 1));
  b.doc("size of the foam patches").field("foam_scale_m", m.foam_scale_m, sim::Bounds::positive());
  b.doc("visible").field("foam_albedo", m.foam_albedo, sim::Bounds::between(0, 1));
  b.doc("at 905 nm").field("foam_lidar_reflectance", m.foam_lidar_reflectance, sim::Bounds::between(0, 1));
}

void bind(sim::Binder& b, FogOptions& f) {
  b.doc("σ: light lost per metre of path (0: clear air)").field("extinction_per_m", f.extinction_per_m, sim::Bounds::between(0, 100));
  b.doc("share of the loss that is scattering, not absorption").field("scattering_albedo", f.scattering_albedo, sim::Bounds::between(0, 1));
  b.doc("g: droplets scatter mostly forward").field("asymmetry", f.asymmetry, sim::Bounds::between(-0.99, 0.99));
}

void bind(sim::Binder& b, LampOptions& l) {
  b.doc("0: no lamps").field("spacing_m", l.spacing_m, sim::Bounds::atLeast(0));
  b.doc("position of the first lamp along the tunnel").field("first_x_m", l.first_x_m);
  b.doc("across the tunnel").field("y_m", l.y_m);
  b.doc("height").field("z_m", l.z_m);
  b.doc("radiant intensity (visible), the same in every direction").field("intensity_w_sr", l.intensity_w_sr, sim::Bounds::atLeast(0));
}

void bind(sim::Binder& b, TunnelOptions& t) {
  b.doc("cross-section").choice("shape", t.shape,
           {{"rectangular", TunnelShape::Rectangular}, {"horseshoe", TunnelShape::Horseshoe},
            {"circular", TunnelShape::Circular}});
  b.doc("wall to wall").field("width_m", t.width_m, sim::Bounds::positive());
  b.doc("floor to crown").field("height_m", t.height_m, sim::Bounds::positive());
  b.doc("along x, from x = 0").field("length_m", t.length_m, sim::Bounds::positive());
  b.doc("triangle length along x").field("segment_m", t.segment_m, sim::Bounds::positive());
  b.doc("facets of the horseshoe arch").field("arch_segments", t.arch_segments, sim::Bounds::between(2, 512));
  b.doc("Circular: the used water's depth at the invert (0: dry). Its level is a flat surface across the pipe, of the `water` material, over the invert below it.").field("water_depth_m", t.water_depth_m, sim::Bounds::atLeast(0));
}

void bind(sim::Binder& b, SurfaceMaterials& s) {
  b.doc("material name of the floor").field("floor", s.floor);
  b.doc("material name of both side walls").field("walls", s.walls);
  b.doc("material name of the ceiling (or arch crown)").field("ceiling", s.ceiling);
  b.doc("material name of the water's surface (circular, water_depth_m > 0)").field("water", s.water);
  b.doc("the pipe under the water, which only the lidar reaches (empty: floor)").field("invert", s.invert);
}

void bind(sim::Binder& b, MeshOptions& m) {
  b.doc("empty: use the procedural tunnel").field("file", m.file);
  b.doc("mesh or material name -> our material").stringMap("materials", m.materials);
  b.doc("for names not listed (empty: error)").field("default_material", m.default_material);
  b.doc("height of the tunnel axis (module placement)").field("axis_height_m", m.axis_height_m);
  int limit = int(m.import_limit_s);
  b.doc("seconds an import may take before the file is taken for malformed").field("import_limit_s", limit, sim::Bounds::between(1, 3600));
  m.import_limit_s = unsigned(std::clamp(limit, 1, 3600));
}
}  // namespace tunnelsim::render

namespace tunnelsim::sim {

void bind(Binder& b, render::SceneOptions& s) {
  b.doc("procedural geometry (when no mesh)").section("tunnel", s.tunnel);
  b.doc("procedural surface -> material").section("surfaces", s.surfaces);
  b.doc("mesh geometry (overrides the procedural one)").section("mesh", s.mesh);
  b.doc("named materials").map("materials", s.materials);
  b.doc("uniform irradiance from distant lamps (W/m²)").field("ambient_irradiance_w_m2", s.ambient_irradiance_w_m2, Bounds::atLeast(0));
  b.doc("tunnel lighting").section("lamps", s.lamps);
  b.doc("the air").section("fog", s.fog);
}

}  // namespace tunnelsim::sim
