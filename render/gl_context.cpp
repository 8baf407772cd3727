#include "render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <fmt/format.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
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
    api_ = loadGlApi([](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); });
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  void makeCurrent() override {
    // We draw into framebuffer objects; the context's own buffer only has to exist.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw GlError("OSMesaMakeCurrent(): failed");
    }
  }
  GlBackend backend() const override { return GlBackend::OsMesa; }

 private:
  static constexpr int kSide = 4;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(kSide * kSide * 4);
};

/// EGL on the surfaceless platform: a context with no window and no pbuffer, drawing only into
/// framebuffer objects.
class EglContext final : public GlContext {
 public:
  EglContext() {
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!getPlatformDisplay) throw GlError("EGL: no eglGetPlatformDisplayEXT");
    display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
      throw GlError(fmt::format("EGL: no surfaceless display (error 0x{:x})", eglGetError()));
    }
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    for (const char* needed : {"EGL_KHR_surfaceless_context", "EGL_KHR_no_config_context", "EGL_KHR_create_context"}) {
      if (!extensions || !std::strstr(extensions, needed)) {
        eglTerminate(display_);
        throw GlError(fmt::format("EGL: the display lacks {}", needed));
      }
    }
    eglBindAPI(EGL_OPENGL_API);
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (context_ == EGL_NO_CONTEXT) {
      eglTerminate(display_);
      throw GlError(fmt::format("eglCreateContext(): no OpenGL 3.3 core context (error 0x{:x})", eglGetError()));
    }
    makeCurrent();
    api_ = loadGlApi([](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); });
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    // The display is shared by every context of the process: eglTerminate would end them all.
  }

  void makeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw GlError(fmt::format("eglMakeCurrent(): failed (error 0x{:x})", eglGetError()));
    }
  }
  GlBackend backend() const override { return GlBackend::Egl; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

std::unique_ptr<GlContext> make(GlBackend backend) {
  if (backend == GlBackend::Egl) return std::make_unique<EglContext>();
  return std::make_unique<OsMesaContext>();
}

/// TUNNELSIM_GL, if set.
GlBackend fromEnvironment() {
  const char* v = std::getenv("TUNNELSIM_GL");
  if (!v || !*v) return GlBackend::Auto;
  if (std::strcmp(v, "osmesa") == 0) return GlBackend::OsMesa;
  if (std::strcmp(v, "egl") == 0) return GlBackend::Egl;
  throw GlError(fmt::format("TUNNELSIM_GL={}: expected osmesa or egl", v));
}

}  // namespace

const char* glBackendName(GlBackend backend) {
  switch (backend) {
    case GlBackend::Auto: return "auto";
    case GlBackend::OsMesa: return "osmesa";
    case GlBackend::Egl: return "egl";
  }
  return "?";
}

std::string GlContext::description() const {
  return fmt::format("{}: {} / OpenGL {}", glBackendName(backend()),
                     reinterpret_cast<const char*>(api_.GetString(GL_RENDERER)),
                     reinterpret_cast<const char*>(api_.GetString(GL_VERSION)));
}

namespace {
std::atomic<bool> g_context_made{false};
}  // namespace

bool glContextMadeInThisProcess() { return g_context_made.load(); }

std::unique_ptr<GlContext> createHeadlessContext(GlBackend backend) {
  g_context_made = true;
  if (backend == GlBackend::Auto) backend = fromEnvironment();
  if (backend != GlBackend::Auto) return make(backend);
  try {
    return make(GlBackend::OsMesa);
  } catch (const GlError& osmesa) {
    try {
      return make(GlBackend::Egl);
    } catch (const GlError& egl) {
      throw GlError(fmt::format("no headless OpenGL context: {}; {}", osmesa.what(), egl.what()));
    }
  }
}

}  // namespace tunnelsim::render
