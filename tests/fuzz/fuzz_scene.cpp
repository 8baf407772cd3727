// Scene YAML (scenes/*.yaml) through the loader a scenario's `scene:` uses.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::sceneTarget(data, size);
  return 0;
}
