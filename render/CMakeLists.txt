add_library(tunnelsim_render
  gl_api.cpp
  lighting.cpp
  gl_context.cpp
  gl_workspace.cpp
  scene.cpp
  renderer.cpp
  renderer_gl.cpp
  surface_cache_gl.cpp
  motion_blur.cpp
  fog.cpp
  noise.cpp
  surface_cache.cpp
  view_culling.cpp
  view_probe.cpp
  lamp_field.cpp
  water.cpp
  scene_export.cpp
)
add_library(tunnelsim::render ALIAS tunnelsim_render)
target_include_directories(tunnelsim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelsim_render
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL assimp::assimp fmt::fmt)
