// Scenario YAML (configs/*.yaml) through the loader a `run` uses.
#include "fuzz_support.hpp"
#include "sim/harness/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tunnelsim;
  const std::string path = fuzz::inputFile(data, size, "fuzz_scenario.yaml");
  fuzz::expectOnlyInputErrors([&] { sim::loadScenario(path); });
  return 0;
}
