// A module's log.csv through the reader `replay` uses, strict and skipping bad rows.
#include <sstream>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tunnelsim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectOnlyInputErrors([&] {
    std::istringstream in(text);
    estimator::readLog(in, "fuzz.csv");
  });
  fuzz::expectOnlyInputErrors([&] {
    std::istringstream in(text);
    estimator::LogReadReport report;
    estimator::readLog(in, "fuzz.csv", {true}, &report);
  });
  return 0;
}
