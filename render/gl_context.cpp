#include "render/gl_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <fmt/format.h>

#include <vector>

namespace tunnelsim::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,  OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_) throw GlError("OSMesaCreateContextAttribs(): no OpenGL 3.3 core context");
    makeCurrent();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  void makeCurrent() override {
    // We draw into framebuffer objects; the context's own buffer only has to exist.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw GlError("OSMesaMakeCurrent(): failed");
    }
  }

  std::string description() const override {
    return fmt::format("{} / OpenGL {}", reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                       reinterpret_cast<const char*>(glGetString(GL_VERSION)));
  }

 private:
  static constexpr int kSide = 4;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(kSide * kSide * 4);
};

}  // namespace

std::unique_ptr<GlContext> createHeadlessContext() { return std::make_unique<OsMesaContext>(); }

}  // namespace tunnelsim::render
