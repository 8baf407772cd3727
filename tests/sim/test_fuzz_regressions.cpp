// Every input a fuzz target ever crashed on (tests/fuzz/regressions/<target>/) goes through that
// very target's code (tests/fuzz/fuzz_targets.hpp) in the normal build: it must end as one of the
// documented input errors, which the target swallows. Anything else escapes and fails here.
#include <gtest/gtest.h>

#include <filesystem>

#include "support.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace tunnelsim::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryStoredFindingEndsAsAnInputError) {
  int inputs = 0;
  for (const auto& target : fs::directory_iterator(test::sourcePath("tests/fuzz/regressions"))) {
    const std::string name = target.path().filename().string();
    ASSERT_TRUE(targets().count(name)) << "regressions for an unknown target: " << name;
    for (const auto& input : fs::directory_iterator(target.path())) {
      ++inputs;
      const std::string bytes = test::slurp(input.path());
      try {
        targets().at(name)(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      } catch (const std::exception& e) {
        ADD_FAILURE() << input.path() << ": escaped as " << typeid(e).name() << ": " << e.what();
      }
    }
  }
  EXPECT_GE(inputs, 8);
  fs::remove_all(scratch());
}

}  // namespace
}  // namespace tunnelsim::fuzz
