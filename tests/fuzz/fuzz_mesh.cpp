// A mesh file through assimp and our mesh scene builder; the first byte picks the format.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tunnelsim::fuzz::meshTarget(data, size);
  return 0;
}
