#pragma once
// A headless OpenGL 3.3 core context. OSMesa today; kept behind this interface because Mesa
// removed OSMesa in 25.1 and an EGL-surfaceless context will have to take its place.

#include <memory>
#include <stdexcept>
#include <string>

namespace tunnelsim::render {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Binds the context to the calling thread.
  virtual void makeCurrent() = 0;
  /// GL_RENDERER and GL_VERSION, for logs and bug reports.
  virtual std::string description() const = 0;
};

/// One context per thread; throws GlError when none can be made.
std::unique_ptr<GlContext> createHeadlessContext();

}  // namespace tunnelsim::render
