#pragma once
// A headless GL context and what is costly to make in it, kept from one renderer to the next:
// the compiled shader programs and the surface cache's render targets. A batch worker draws
// run after run with one, so a short run does not pay for a context, a compile and a texture
// allocation each time.

#include <memory>
#include <vector>

#include "render/gl_backend.hpp"

namespace tunnelsim::render {

class GlWorkspace {
 public:
  /// Makes the context; throws GlError when none can be made.
  explicit GlWorkspace(GlBackend backend = GlBackend::Auto);
  ~GlWorkspace();
  GlWorkspace(const GlWorkspace&) = delete;
  GlWorkspace& operator=(const GlWorkspace&) = delete;

  /// Programs linked and render targets made so far (for the bench and tests).
  int programsLinked() const;
  int targetsMade() const;

  struct Shared;  ///< the GL side (render/renderer_gl.hpp)
  Shared& shared() { return *shared_; }

 private:
  std::unique_ptr<Shared> shared_;
};

/// A worker's workspaces, one for each renderer a run draws with at once (a module of several
/// sensors has one each), each made when first asked for and kept.
class GlWorkspaces {
 public:
  explicit GlWorkspaces(GlBackend backend = GlBackend::Auto) : backend_(backend) {}
  GlWorkspace& at(size_t i) {
    while (workspaces_.size() <= i) workspaces_.push_back(std::make_unique<GlWorkspace>(backend_));
    return *workspaces_[i];
  }

 private:
  GlBackend backend_;
  std::vector<std::unique_ptr<GlWorkspace>> workspaces_;
};

}  // namespace tunnelsim::render
