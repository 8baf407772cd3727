#include "render/renderer_gl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "render/noise.hpp"
#include "render/shaders.hpp"
#include "render/water.hpp"

namespace tunnelsim::render {

namespace {

/// The driver's log when `object` (a shader or a program) did not reach `status`.
template <class GetStatus, class GetLog>
std::optional<std::string> failureLog(GLuint object, GLenum status, GetStatus get_status, GetLog get_log) {
  GLint ok = GL_FALSE;
  get_status(object, status, &ok);
  if (ok) return std::nullopt;
  char log[4096] = {};
  get_log(object, sizeof log, nullptr, log);
  return std::string(log);
}

GLuint compile(const GlApi& gl, GLenum kind, const char* source) {
  const GLuint shader = gl.CreateShader(kind);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  if (const auto log = failureLog(shader, GL_COMPILE_STATUS, gl.GetShaderiv, gl.GetShaderInfoLog)) {
    gl.DeleteShader(shader);
    throw GlError(fmt::format("Renderer: shader does not compile: {}", *log));
  }
  return shader;
}

}  // namespace

GLuint linkProgram(const GlApi& gl, const char* vertex, const char* fragment) {
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  if (const auto log = failureLog(program, GL_LINK_STATUS, gl.GetProgramiv, gl.GetProgramInfoLog)) {
    throw GlError(fmt::format("Renderer: program does not link: {}", *log));
  }
  return program;
}

bool cosineBeams(const Lighting& lighting) {
  return std::all_of(lighting.spots.begin(), lighting.spots.end(),
                     [](const SpotLight& s) { return s.cos_exponent == 1.0; });
}

bool laserSpeckle(const Lighting& lighting) { return lighting.projector && lighting.projector->speckle_contrast > 0; }

int projectorPattern(const Lighting& lighting) {
  return lighting.projector ? static_cast<int>(lighting.projector->pattern) : -1;
}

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

double phaseIn(double origin_m, double period_m) {
  return period_m > 0 ? origin_m - period_m * std::floor(origin_m / period_m) : 0.0;
}

std::string shaderDefines(const Material& m, const Lighting& lighting, LampCounts lamps, double fog_per_m,
                          bool cached, bool bake) {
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
      {"LAMPS", std::to_string(int(lamps.near + lamps.far > 0 || lamps.field))},
      {"LAMPS_NEAR", std::to_string(lamps.near)},
      {"LAMPS_FAR", std::to_string(lamps.far)},
      {"LAMP_FIELD", std::to_string(int(lamps.field))},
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

std::string glsl(const std::string& body) { return "#version 330 core\n" + body; }
std::string sceneVertexShader(const std::string& defines) {
  return glsl(defines + fmt::format("#define CHUNK_M {:.1f}\n", kChunkM) + shaders::kVertex);
}

void setProjection(const GlApi& gl, GLuint program, const Intrinsics& k, double near_m, double far_m) {
  auto u = [&](const char* name) { return gl.GetUniformLocation(program, name); };
  gl.UseProgram(program);
  gl.Uniform4f(u("u_intrinsics"), float(k.fx), float(k.fy), float(k.cx), float(k.cy));
  gl.Uniform2f(u("u_size"), float(k.width), float(k.height));
  gl.Uniform2f(u("u_near_far"), float(near_m), float(far_m));
}

bool cacheable(const Material& m) { return (m.contrast != 0 && m.octaves > 0) || m.relief_m > 0; }

void floatTarget(const GlApi& gl, int width, int height, GLuint& texture, GLuint& fbo, GLint wrap_s) {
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

}  // namespace tunnelsim::render
