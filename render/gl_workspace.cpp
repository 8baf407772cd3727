#include "render/gl_workspace.hpp"

#include <fmt/format.h>

#include <vector>

#include "render/renderer_gl.hpp"

namespace tunnelsim::render {
namespace {

/// Every uniform of the program's default block back to 0, as a fresh link leaves it.
void resetUniforms(const GlApi& gl, GLuint program) {
  GLint count = 0;
  gl.GetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
  gl.UseProgram(program);
  for (GLint i = 0; i < count; ++i) {
    GLchar name[256];
    GLint size = 0;
    GLenum type = 0;
    gl.GetActiveUniform(program, GLuint(i), sizeof name, nullptr, &size, &type, name);
    const GLint at = gl.GetUniformLocation(program, name);
    if (at < 0) continue;
    const std::vector<GLfloat> zeros(size_t(16) * size, 0.f);
    const std::vector<GLint> int_zeros(size_t(4) * size, 0);
    switch (type) {
      case GL_FLOAT: gl.Uniform1fv(at, size, zeros.data()); break;
      case GL_FLOAT_VEC2: gl.Uniform2fv(at, size, zeros.data()); break;
      case GL_FLOAT_VEC3: gl.Uniform3fv(at, size, zeros.data()); break;
      case GL_FLOAT_VEC4: gl.Uniform4fv(at, size, zeros.data()); break;
      case GL_FLOAT_MAT3: gl.UniformMatrix3fv(at, size, GL_FALSE, zeros.data()); break;
      case GL_INT:
      case GL_BOOL:
      case GL_SAMPLER_2D: gl.Uniform1iv(at, size, int_zeros.data()); break;
      default: throw GlError(fmt::format("GlWorkspace: uniform '{}' of a type it cannot reset (0x{:x})", name, type));
    }
  }
}

}  // namespace

GlWorkspace::Shared::Shared(GlBackend backend) : context(createHeadlessContext(backend)) {}

GlWorkspace::Shared::~Shared() {
  const GlApi& gl = api();
  context->makeCurrent();
  for (const auto& [program, sources] : program_sources_) gl.DeleteProgram(program);
  for (const FloatTarget& t : all_targets_) {
    gl.DeleteTextures(1, &t.texture);
    gl.DeleteFramebuffers(1, &t.fbo);
  }
}

GLuint GlWorkspace::Shared::acquireProgram(const std::string& vertex, const std::string& fragment) {
  std::vector<GLuint>& spare = spare_programs_[{vertex, fragment}];
  if (spare.empty()) {
    const GLuint program = linkProgram(api(), vertex.c_str(), fragment.c_str());
    program_sources_[program] = {vertex, fragment};
    ++programs_linked;
    return program;
  }
  const GLuint program = spare.back();
  spare.pop_back();
  resetUniforms(api(), program);
  return program;
}

void GlWorkspace::Shared::releaseProgram(GLuint program) {
  spare_programs_[program_sources_.at(program)].push_back(program);
}

FloatTarget GlWorkspace::Shared::acquireTarget(int width, int height, GLint wrap_s) {
  std::vector<FloatTarget>& spare = spare_targets_[{width, height, wrap_s}];
  if (spare.empty()) {
    FloatTarget t;
    floatTarget(api(), width, height, t.texture, t.fbo, wrap_s);
    all_targets_.push_back(t);
    ++targets_made;
    return t;
  }
  const FloatTarget t = spare.back();
  spare.pop_back();
  return t;
}

void GlWorkspace::Shared::releaseTarget(int width, int height, GLint wrap_s, FloatTarget target) {
  spare_targets_[{width, height, wrap_s}].push_back(target);
}

GlWorkspace::GlWorkspace(GlBackend backend) : shared_(std::make_unique<Shared>(backend)) {}
GlWorkspace::~GlWorkspace() = default;
int GlWorkspace::programsLinked() const { return shared_->programs_linked; }
int GlWorkspace::targetsMade() const { return shared_->targets_made; }

}  // namespace tunnelsim::render
