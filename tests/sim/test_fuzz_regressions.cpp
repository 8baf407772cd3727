// Every input a fuzz target ever crashed on (tests/fuzz/regressions/<target>/) goes through the
// same loader in the normal build and must end as one of the documented input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "estimator/sensor_log.hpp"
#include "render/scene.hpp"
#include "sim/harness/batch.hpp"
#include "sim/harness/check.hpp"
#include "sim/harness/config.hpp"
#include "sim/harness/fit.hpp"
#include "support.hpp"

namespace tunnelsim::sim {
namespace {

namespace fs = std::filesystem;

/// A scratch copy of configs/ and scenes/, as the fuzz targets use, so relative paths resolve.
fs::path scratchTree() {
  const fs::path dir = test::freshTestDir("fuzz_regressions");
  for (const char* sub : {"configs", "scenes"}) {
    fs::copy(test::sourcePath(sub), dir / sub, fs::copy_options::recursive);
  }
  return dir;
}

std::string writeInput(const fs::path& tree, const std::string& bytes, const std::string& name) {
  const fs::path p = tree / "configs" / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

/// The target's loader on `bytes`, as tests/fuzz/<target>.cpp calls it.
void load(const std::string& target, const std::string& bytes, const fs::path& tree) {
  if (target == "fuzz_scenario") {
    loadScenario(writeInput(tree, bytes, "fuzz_scenario.yaml"));
  } else if (target == "fuzz_scene") {
    loadSceneOptions(writeInput(tree, bytes, "fuzz_scene.yaml"));
  } else if (target == "fuzz_batch" && !bytes.empty()) {
    const std::string path = writeInput(tree, bytes.substr(1), "fuzz_batch.yaml");
    switch (static_cast<uint8_t>(bytes[0]) % 3) {
      case 0: loadBatch(path); break;
      case 1: loadCheckSuite(path); break;
      default: loadFit(path); break;
    }
  } else if (target == "fuzz_log") {
    std::istringstream in(bytes);
    estimator::readLog(in, "fuzz.csv");
  } else if (target == "fuzz_mesh" && !bytes.empty()) {
    static const char* const kFormats[] = {"obj", "ply", "stl", "gltf", "glb"};
    render::SceneOptions options;
    options.mesh.file = writeInput(tree, bytes.substr(1), std::string("fuzz_mesh.") +
                                                              kFormats[static_cast<uint8_t>(bytes[0]) % 5]);
    options.materials["m"] = render::Material{};
    options.mesh.default_material = "m";
    render::loadMeshScene(options);
  }
}

TEST(FuzzRegressions, EveryStoredFindingEndsAsAnInputError) {
  const fs::path tree = scratchTree();
  int inputs = 0;
  for (const auto& target : fs::directory_iterator(test::sourcePath("tests/fuzz/regressions"))) {
    for (const auto& input : fs::directory_iterator(target.path())) {
      ++inputs;
      const std::string name = target.path().filename().string();
      try {
        load(name, test::slurp(input.path()), tree);
      } catch (const ConfigError&) {
      } catch (const render::SceneError&) {
      } catch (const estimator::LogError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << input.path() << ": escaped as " << typeid(e).name() << ": " << e.what();
      }
    }
  }
  EXPECT_GE(inputs, 4);
}

}  // namespace
}  // namespace tunnelsim::sim
