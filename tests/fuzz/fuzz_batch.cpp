// Batch, check-suite and fit YAML: one target, the first byte picks the loader.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::batchTarget(data, size);
  return 0;
}
