#include "render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <fmt/format.h>

#include "render/shaders.hpp"

#include <cmath>

namespace tunnelsim::render {

Intrinsics Intrinsics::centred(int side, double f_px) {
  return Intrinsics{side, side, f_px, f_px, 0.5 * side, 0.5 * side};
}

double Projector::peakIntensity() const {
  const double span = 2 * std::tan(half_fov_rad);      // pattern width in tangent-plane units
  const double elements = span / pitch_rad;            // dots (or lines) across
  if (pattern == PatternKind::Lines) {
    // Each line carries power/elements along its length `span`, Gaussian across.
    return power_w / elements / (span * std::sqrt(2 * M_PI) * sigma_rad);
  }
  return power_w / (elements * elements) / (2 * M_PI * sigma_rad * sigma_rad);
}

namespace {

/// The noise level above which a point is wet, for a wet share `fraction` of a unit-σ field
/// (the inverse of the normal CDF).
double wetThreshold(double fraction) {
  if (fraction <= 0) return 1e9;
  if (fraction >= 1) return -1e9;
  // Bisection on the normal CDF: exact to 1e-6, and this runs once per material.
  double lo = -8, hi = 8;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double above = 0.5 * std::erfc(mid / std::sqrt(2.0));
    (above > fraction ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

GLuint compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw GlError(fmt::format("Renderer: shader does not compile: {}", log));
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw GlError(fmt::format("Renderer: program does not link: {}", log));
  }
  return program;
}

}  // namespace

struct Renderer::Gl {
  GLuint program = 0, vao = 0, vbo = 0, fbo = 0, color = 0, depth = 0;
  GLsizei vertex_count = 0;
  GLint u(const char* name) const { return glGetUniformLocation(program, name); }
};

Renderer::Renderer(const Scene& scene, Intrinsics intrinsics, double near_m, double far_m)
    : context_(createHeadlessContext()), gl_(std::make_unique<Gl>()), intrinsics_(intrinsics),
      near_m_(near_m), far_m_(far_m) {
  if (scene.materials().size() > kMaxMaterials) {
    throw SceneError(fmt::format("Renderer: at most {} materials per scene", kMaxMaterials));
  }
  gl_->program = link(shaders::kVertex, shaders::kFragment);

  // Interleaved vertices: position (3 float), normal (3 float), material (1 int).
  struct Packed {
    float p[3], n[3];
    GLint material;
  };
  std::vector<Packed> packed;
  packed.reserve(scene.vertices().size());
  for (const Vertex& v : scene.vertices()) {
    packed.push_back({{v.p_world.x(), v.p_world.y(), v.p_world.z()},
                      {v.normal_world.x(), v.normal_world.y(), v.normal_world.z()},
                      v.material});
  }
  gl_->vertex_count = static_cast<GLsizei>(packed.size());
  glGenVertexArrays(1, &gl_->vao);
  glBindVertexArray(gl_->vao);
  glGenBuffers(1, &gl_->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo);
  glBufferData(GL_ARRAY_BUFFER, packed.size() * sizeof(Packed), packed.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, p));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Packed), (void*)offsetof(Packed, n));
  glVertexAttribIPointer(2, 1, GL_INT, sizeof(Packed), (void*)offsetof(Packed, material));
  for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);

  glGenTextures(1, &gl_->color);
  glBindTexture(GL_TEXTURE_2D, gl_->color);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, intrinsics.width, intrinsics.height, 0, GL_RGBA,
               GL_FLOAT, nullptr);
  glGenRenderbuffers(1, &gl_->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, intrinsics.width, intrinsics.height);
  glGenFramebuffers(1, &gl_->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl_->color, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("Renderer: float framebuffer is incomplete");
  }

  glUseProgram(gl_->program);
  GLfloat materials[kMaxMaterials * 4][4] = {};
  for (size_t i = 0; i < scene.materials().size(); ++i) {
    const Material& m = scene.materials()[i];
    const GLfloat packed[4][4] = {
        {float(m.albedo), float(m.contrast), float(m.grain_m), float(m.octaves)},
        {float(m.relief_m), float(m.relief_scale_m), float(m.specular), float(m.roughness)},
        {float(m.tile_size_m), float(m.grout_width_m), float(m.grout_albedo), float(wetThreshold(m.wet_fraction))},
        {float(m.wet_scale_m), float(m.wet_darkening), 0.f, 0.f}};
    std::copy(&packed[0][0], &packed[0][0] + 16, &materials[4 * i][0]);
  }
  glUniform4fv(gl_->u("u_material"), kMaxMaterials * 4, &materials[0][0]);
  const LampOptions& lamps = scene.lamps();
  glUniform4f(gl_->u("u_lamps"), float(lamps.spacing_m), float(lamps.first_x_m), float(lamps.y_m),
              float(lamps.z_m));
  glUniform1f(gl_->u("u_lamp_intensity"), lamps.spacing_m > 0 ? float(lamps.intensity_w_sr) : 0.f);
  glUniform1f(gl_->u("u_scene_length"), float(scene.length()));
  glUniform4f(gl_->u("u_intrinsics"), float(intrinsics.fx), float(intrinsics.fy),
              float(intrinsics.cx), float(intrinsics.cy));
  glUniform2f(gl_->u("u_size"), float(intrinsics.width), float(intrinsics.height));
  glUniform2f(gl_->u("u_near_far"), float(near_m), float(far_m));
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  readback_.resize(size_t(intrinsics.width) * intrinsics.height * 4);
}

Renderer::~Renderer() {
  context_->makeCurrent();
  glDeleteFramebuffers(1, &gl_->fbo);
  glDeleteRenderbuffers(1, &gl_->depth);
  glDeleteTextures(1, &gl_->color);
  glDeleteBuffers(1, &gl_->vbo);
  glDeleteVertexArrays(1, &gl_->vao);
  glDeleteProgram(gl_->program);
}

RenderedView Renderer::render(const Eigen::Isometry3d& T_world_camera, const Lighting& lighting) {
  if (lighting.spots.size() > kMaxSpots) {
    throw SceneError(fmt::format("Renderer: at most {} spot lights", kMaxSpots));
  }
  context_->makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glViewport(0, 0, intrinsics_.width, intrinsics_.height);
  glUseProgram(gl_->program);
  glBindVertexArray(gl_->vao);

  const Eigen::Matrix3f R_camera_world = T_world_camera.linear().transpose().cast<float>();
  const Eigen::Vector3f camera_world = T_world_camera.translation().cast<float>();
  glUniformMatrix3fv(gl_->u("u_R_camera_world"), 1, GL_FALSE, R_camera_world.data());
  glUniform3fv(gl_->u("u_camera_world"), 1, camera_world.data());
  glUniform1f(gl_->u("u_ambient"), float(lighting.ambient_irradiance_w_m2));
  glUniform1i(gl_->u("u_spot_count"), GLint(lighting.spots.size()));
  for (size_t s = 0; s < lighting.spots.size(); ++s) {
    const SpotLight& spot = lighting.spots[s];
    const Eigen::Vector3f p = spot.p_world.cast<float>();
    const Eigen::Vector3f axis = spot.axis_world.normalized().cast<float>();
    const std::string index = fmt::format("[{}]", s);
    glUniform3fv(gl_->u(("u_spot_pos" + index).c_str()), 1, p.data());
    glUniform3fv(gl_->u(("u_spot_axis" + index).c_str()), 1, axis.data());
    glUniform2f(gl_->u(("u_spot_beam" + index).c_str()), float(spot.intensity_w_sr),
                float(spot.cos_exponent));
  }

  const bool projecting = lighting.projector.has_value();
  glUniform1i(gl_->u("u_sl_on"), projecting);
  if (projecting) {
    const Projector& p = *lighting.projector;
    const Eigen::Matrix3f R_projector_world = p.T_world_projector.linear().transpose().cast<float>();
    const Eigen::Vector3f origin = p.T_world_projector.translation().cast<float>();
    glUniformMatrix3fv(gl_->u("u_sl_R"), 1, GL_FALSE, R_projector_world.data());
    glUniform3fv(gl_->u("u_sl_pos"), 1, origin.data());
    glUniform1i(gl_->u("u_sl_pattern"), static_cast<GLint>(p.pattern));
    glUniform4f(gl_->u("u_sl_shape"), float(p.pitch_rad), float(p.sigma_rad), float(std::tan(p.half_fov_rad)),
                float(p.peakIntensity()));
  }

  glClearColor(0.f, float(far_m_), float(far_m_), -1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDrawArrays(GL_TRIANGLES, 0, gl_->vertex_count);
  glReadPixels(0, 0, intrinsics_.width, intrinsics_.height, GL_RGBA, GL_FLOAT, readback_.data());

  const cv::Mat rgba(intrinsics_.height, intrinsics_.width, CV_32FC4, readback_.data());
  RenderedView view;
  view.radiance.create(intrinsics_.height, intrinsics_.width, CV_32F);
  view.depth_m.create(intrinsics_.height, intrinsics_.width, CV_32F);
  const int from_to[] = {0, 0, 1, 1};
  cv::Mat outputs[] = {view.radiance, view.depth_m};
  cv::mixChannels(&rgba, 1, outputs, 2, from_to, 2);
  return view;
}

}  // namespace tunnelsim::render
