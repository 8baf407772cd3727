#pragma once
// The body of every fuzz target, by name: the libFuzzer entry points (tests/fuzz/fuzz_*.cpp)
// and the regression test that replays stored findings in the normal build call the very same
// code. Each writes its input where its loader reads it and swallows only the documented input
// errors; anything else escaping is a finding.

#include <cstddef>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/experiments/check.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/experiments/fit.hpp"
#include "estimator/autopilot_log.hpp"
#include "estimator/flown_path.hpp"
#include "estimator/dataflash.hpp"
#include "estimator/ulog.hpp"

namespace tunnelsim::fuzz {

/// A scenario file.
inline void scenarioTarget(const uint8_t* data, size_t size) {
  const std::string path = inputFile(data, size, "fuzz_scenario.yaml");
  expectOnlyInputErrors([&] { sim::loadScenario(path); });
}

/// A scene file.
inline void sceneTarget(const uint8_t* data, size_t size) {
  const std::string path = inputFile(data, size, "fuzz_scene.yaml");
  expectOnlyInputErrors([&] { sim::loadSceneOptions(path); });
}

/// A batch, check-suite or fit file: the first byte picks the loader.
inline void batchTarget(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const std::string path = inputFile(data + 1, size - 1, "fuzz_batch.yaml");
  expectOnlyInputErrors([&] {
    switch (data[0] % 3) {
      case 0: sim::loadBatch(path); break;
      case 1: sim::loadCheckSuite(path); break;
      default: sim::loadFit(path); break;
    }
  });
}

/// A log, strict and with bad rows skipped.
inline void logTarget(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expectOnlyInputErrors([&] {
    std::istringstream in(text);
    estimator::readLog(in, "fuzz.csv");
  });
  expectOnlyInputErrors([&] {
    std::istringstream in(text);
    estimator::LogReadReport report;
    estimator::readLog(in, "fuzz.csv", {true}, &report);
  });
}

/// A ULog file, every topic's every field read back, its ground truth, path and readouts.
inline void ulogTarget(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  expectOnlyInputErrors([&] {
    const estimator::ULogFile file = estimator::readULog(bytes, "fuzz.ulg");
    for (const estimator::ULogTopic& t : file.topics) {
      for (size_t k = 0; k < t.samples.size(); ++k) {
        for (const estimator::ULogField& f : t.format->fields) {
          if (t.has(f.name)) t.value(k, f.name);
        }
      }
    }
    estimator::groundTruthFromULog(file);
    expectOnlyInputErrors([&] { estimator::flownPath(file); });
    estimator::fromULog(file);
  });
}

/// A DataFlash log, every message's every column read back, its ground truth, path and readouts.
inline void dataflashTarget(const uint8_t* data, size_t size) {
  expectOnlyInputErrors([&] {
    const estimator::DataFlashFile file = estimator::readDataFlash(std::string(reinterpret_cast<const char*>(data), size), "fuzz.bin");
    for (const auto& [name, messages] : file.messages) {
      for (size_t k = 0; k < messages.payloads.size(); ++k) {
        for (const std::string& column : messages.format->columns) {
          if (messages.has(column)) messages.value(k, column);
          else messages.text(k, column);
        }
      }
    }
    estimator::groundTruthFromDataFlash(file);
    expectOnlyInputErrors([&] { estimator::flownPath(file); });
    estimator::fromDataFlash(file);
  });
}

/// A mesh through assimp: the first byte picks the format.
inline void meshTarget(const uint8_t* data, size_t size) {
  if (size == 0) return;
  static const char* const kFormats[] = {"obj", "ply", "stl", "gltf", "glb"};
  render::SceneOptions options;
  options.mesh.file = inputFile(data + 1, size - 1, std::string("fuzz_mesh.") + kFormats[data[0] % 5]);
  options.materials["m"] = render::Material{};
  options.mesh.default_material = "m";
  options.mesh.import_limit_s = 3;  // far past any real mesh of a few bytes to 64 kB
  expectOnlyInputErrors([&] { render::loadMeshScene(options); });
}

using Target = void (*)(const uint8_t*, size_t);

/// Each target by its executable's name (tests/fuzz/regressions/<name>/ holds its findings).
inline const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> all = {{"fuzz_scenario", scenarioTarget},
                                                    {"fuzz_scene", sceneTarget},
                                                    {"fuzz_batch", batchTarget},
                                                    {"fuzz_ulog", ulogTarget},
                                                    {"fuzz_dataflash", dataflashTarget},
                                                    {"fuzz_log", logTarget},
                                                    {"fuzz_mesh", meshTarget}};
  return all;
}

}  // namespace tunnelsim::fuzz
