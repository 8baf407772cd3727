// Scene YAML (scenes/*.yaml) through the loader a scenario's `scene:` uses.
#include "fuzz_support.hpp"
#include "sim/harness/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tunnelsim;
  const std::string path = fuzz::inputFile(data, size, "fuzz_scene.yaml");
  fuzz::expectOnlyInputErrors([&] { sim::loadSceneOptions(path); });
  return 0;
}
