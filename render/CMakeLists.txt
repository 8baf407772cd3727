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

# The GLSL sources (render/shaders/) embedded as string constants at build time, so that they
# stay files to read, diff and check: render/shaders.hpp in the build folder.
set(shader_dir ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
set(shader_parts scene.vert surface_interface.glsl noise.glsl material.glsl light.glsl surface_main.glsl
                 full_screen.vert box_filter.frag)
set(shaders_header ${CMAKE_CURRENT_BINARY_DIR}/generated/render/shaders.hpp)
list(TRANSFORM shader_parts PREPEND ${shader_dir}/ OUTPUT_VARIABLE shader_files)
add_custom_command(
  OUTPUT ${shaders_header}
  COMMAND ${CMAKE_COMMAND} -DOUT=${shaders_header}
          "-DSHADERS=kVertex=scene.vert|kFragment=surface_interface.glsl,noise.glsl,material.glsl,light.glsl,surface_main.glsl|kFullScreen=full_screen.vert|kBoxFilter=box_filter.frag"
          -P ${shader_dir}/embed.cmake
  DEPENDS ${shader_files} ${shader_dir}/embed.cmake
  COMMENT "Embedding the GLSL sources"
  VERBATIM)
target_sources(tunnelsim_render PRIVATE ${shaders_header})
target_include_directories(tunnelsim_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
