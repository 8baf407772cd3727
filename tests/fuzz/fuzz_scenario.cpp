// Scenario YAML (configs/*.yaml) through the loader a `run` uses.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::scenarioTarget(data, size);
  return 0;
}
