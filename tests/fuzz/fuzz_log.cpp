// A module's log.csv through the reader `replay` uses, strict and skipping bad rows.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::logTarget(data, size);
  return 0;
}
