#pragma once
// A headless OpenGL 3.3 core context: OSMesa, or EGL without a surface (Mesa removed OSMesa in
// 25.1; EGL also reaches a GPU where there is one). The renderer calls GL only through the
// context's own function table, so either backend serves the same code.

#include <memory>
#include <stdexcept>
#include <string>

#include "render/gl_api.hpp"

namespace tunnelsim::render {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class GlBackend {
  Auto,    ///< TUNNELSIM_GL (osmesa | egl) when set, else OSMesa, else EGL
  OsMesa,  ///< Mesa's off-screen renderer (llvmpipe)
  Egl,     ///< EGL, surfaceless platform (llvmpipe here; a GPU's driver where there is one)
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Binds the context to the calling thread.
  virtual void makeCurrent() = 0;
  /// The GL functions of this context (valid while it is current).
  const GlApi& api() const { return api_; }
  /// Backend, GL_RENDERER and GL_VERSION, for logs and bug reports.
  std::string description() const;
  virtual GlBackend backend() const = 0;

 protected:
  GlApi api_;
};

/// One context per thread; throws GlError when none can be made (naming what was tried).
std::unique_ptr<GlContext> createHeadlessContext(GlBackend backend = GlBackend::Auto);
/// Whether this process has made a GL context: once it has, the driver's threads and locks
/// exist, and a forked child must not use GL (it would wait on threads it does not have).
bool glContextMadeInThisProcess();
const char* glBackendName(GlBackend backend);

}  // namespace tunnelsim::render
