#include "render/gl_api.hpp"

#include <string>

#include "render/gl_context.hpp"

namespace tunnelsim::render {

GlApi loadGlApi(const std::function<void*(const char*)>& lookup) {
  GlApi api;
#define TUNNELSIM_GL_LOAD(type, name)                                                       \
  api.name = reinterpret_cast<type>(lookup("gl" #name));                                   \
  if (!api.name) throw GlError(std::string("loadGlApi(): the context has no gl" #name));
  TUNNELSIM_GL_FUNCTIONS(TUNNELSIM_GL_LOAD)
#undef TUNNELSIM_GL_LOAD
  return api;
}

}  // namespace tunnelsim::render
