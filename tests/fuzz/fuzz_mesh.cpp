// A mesh file through assimp and our mesh scene builder; the first byte picks the format.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tunnelsim;
  if (size == 0) return 0;
  static const char* const kFormats[] = {"obj", "ply", "stl", "gltf", "glb"};
  const std::string path = fuzz::inputFile(data + 1, size - 1, std::string("fuzz_mesh.") + kFormats[data[0] % 5]);
  render::SceneOptions options;
  options.mesh.file = path;
  options.materials["m"] = render::Material{};
  options.mesh.default_material = "m";
  fuzz::expectOnlyInputErrors([&] { render::loadMeshScene(options); });
  return 0;
}
