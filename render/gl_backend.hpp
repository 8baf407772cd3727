#pragma once
// Which headless GL a renderer draws with, and its errors: what a caller of the renderer needs
// to know of GL, without GL's own headers (render/gl_context.hpp has those).

#include <stdexcept>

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

/// Whether this process has made a GL context: once it has, the driver's threads and locks
/// exist, and a forked child must not use GL (it would wait on threads it does not have).
bool glContextMadeInThisProcess();
const char* glBackendName(GlBackend backend);

}  // namespace tunnelsim::render
