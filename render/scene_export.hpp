#pragma once
// Writes a scene's triangles (one mesh per material) to a file any viewer opens, via assimp.

#include <string>

#include "render/scene.hpp"

namespace tunnelsim::render {

/// The format follows the extension: .obj, .gltf, .glb, .ply, .stl; throws SceneError.
void exportScene(const Scene& scene, const std::string& path);

}  // namespace tunnelsim::render
