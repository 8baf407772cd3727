// A ULog file through the reader `replay` will take autopilot logs with.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::ulogTarget(data, size);
  return 0;
}
