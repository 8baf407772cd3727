#pragma once
// A headless OpenGL 3.3 core context: OSMesa, or EGL without a surface (Mesa removed OSMesa in
// 25.1; EGL also reaches a GPU where there is one). The renderer calls GL only through the
// context's own function table, so either backend serves the same code.

#include <memory>
#include <string>

#include "render/gl_api.hpp"
#include "render/gl_backend.hpp"

namespace tunnelsim::render {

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

}  // namespace tunnelsim::render
