// Batch, check-suite and fit YAML: one target, the first byte picks the loader.
#include "fuzz_support.hpp"
#include "sim/harness/batch.hpp"
#include "sim/harness/check.hpp"
#include "sim/harness/fit.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tunnelsim;
  if (size == 0) return 0;
  const std::string path = fuzz::inputFile(data + 1, size - 1, "fuzz_batch.yaml");
  fuzz::expectOnlyInputErrors([&] {
    switch (data[0] % 3) {
      case 0: sim::loadBatch(path); break;
      case 1: sim::loadCheckSuite(path); break;
      default: sim::loadFit(path); break;
    }
  });
  return 0;
}
