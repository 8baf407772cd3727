// A DataFlash log through the reader `replay` takes ArduPilot logs with.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::dataflashTarget(data, size);
  return 0;
}
