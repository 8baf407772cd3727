#pragma once
// The OpenGL functions the renderer calls, as pointers resolved from whichever headless context
// made them (OSMesa or EGL): the program links no GL library, so the two backends can live in
// one binary and a call always goes to the context that is current.

#include <GL/glcorearb.h>

#include <functional>

namespace tunnelsim::render {

#define TUNNELSIM_GL_FUNCTIONS(X)                                                        \
  X(PFNGLATTACHSHADERPROC, AttachShader) X(PFNGLBINDBUFFERPROC, BindBuffer)             \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer) X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer) \
  X(PFNGLBINDTEXTUREPROC, BindTexture) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)     \
  X(PFNGLBUFFERDATAPROC, BufferData) X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) \
  X(PFNGLCLEARPROC, Clear) X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                     \
  X(PFNGLCOMPILESHADERPROC, CompileShader) X(PFNGLCREATEPROGRAMPROC, CreateProgram)     \
  X(PFNGLCREATESHADERPROC, CreateShader) X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)       \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers) X(PFNGLDELETEPROGRAMPROC, DeleteProgram) \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers) X(PFNGLDELETESHADERPROC, DeleteShader) \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures) X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) \
  X(PFNGLDISABLEPROC, Disable) X(PFNGLDRAWARRAYSPROC, DrawArrays) X(PFNGLDRAWBUFFERSPROC, DrawBuffers) \
  X(PFNGLENABLEPROC, Enable) X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                           \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D) X(PFNGLGENBUFFERSPROC, GenBuffers) \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) \
  X(PFNGLGENTEXTURESPROC, GenTextures) X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)     \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog) X(PFNGLGETPROGRAMIVPROC, GetProgramiv) \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) X(PFNGLGETSHADERIVPROC, GetShaderiv)   \
  X(PFNGLGETSTRINGPROC, GetString) X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)   \
  X(PFNGLLINKPROGRAMPROC, LinkProgram) X(PFNGLPIXELSTOREIPROC, PixelStorei)             \
  X(PFNGLREADBUFFERPROC, ReadBuffer) X(PFNGLREADPIXELSPROC, ReadPixels)                 \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage) X(PFNGLSHADERSOURCEPROC, ShaderSource) \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D) X(PFNGLUNIFORM1FPROC, Uniform1f) X(PFNGLUNIFORM2FPROC, Uniform2f) \
  X(PFNGLUNIFORM2FVPROC, Uniform2fv) X(PFNGLUNIFORM3FVPROC, Uniform3fv) X(PFNGLUNIFORM4FPROC, Uniform4f) \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv) X(PFNGLUSEPROGRAMPROC, UseProgram)     \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) X(PFNGLVIEWPORTPROC, Viewport)   \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer) X(PFNGLUNIFORM1IPROC, Uniform1i) \
  X(PFNGLUNIFORM1IVPROC, Uniform1iv) X(PFNGLUNIFORM1FVPROC, Uniform1fv)                 \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri) X(PFNGLUNIFORM4FVPROC, Uniform4fv)                 \
  X(PFNGLGETACTIVEUNIFORMPROC, GetActiveUniform) X(PFNGLACTIVETEXTUREPROC, ActiveTexture)

/// One pointer per function, named without the `gl` prefix: `gl.DrawArrays(...)`.
struct GlApi {
#define TUNNELSIM_GL_MEMBER(type, name) type name = nullptr;
  TUNNELSIM_GL_FUNCTIONS(TUNNELSIM_GL_MEMBER)
#undef TUNNELSIM_GL_MEMBER
};

/// Resolves every function with `lookup("glName")`; throws GlError naming the first one missing.
GlApi loadGlApi(const std::function<void*(const char*)>& lookup);

}  // namespace tunnelsim::render
