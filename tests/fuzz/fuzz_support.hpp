#pragma once
// What every fuzz target shares: a scratch copy of configs/ and scenes/ (so that an input's
// relative `base:`, `batch:` and `scene:` paths resolve as they do in the repository), the
// input written there as a file, and the errors a loader is allowed to throw for bad input.
// Anything else escaping a loader (a crash, a sanitizer report, another exception) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "estimator/sensor_log.hpp"
#include "render/scene.hpp"
#include "sim/config/binder.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::fuzz {

namespace fs = std::filesystem;

/// <tmp>/tunnelsim-fuzz-<pid>/{configs,scenes}, made once per process.
inline const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("tunnelsim-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    for (const char* sub : {"configs", "scenes"}) {
      fs::copy(fs::path(TUNNELSIM_SOURCE_DIR) / sub, d / sub, fs::copy_options::recursive);
    }
    return d;
  }();
  return dir;
}

/// Writes the input to configs/<name> in the scratch copy and returns its path.
inline std::string inputFile(const uint8_t* data, size_t size, const std::string& name) {
  const fs::path p = scratch() / "configs" / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p.string();
}

/// Runs a loader; the errors it documents for bad input are expected, not findings.
template <typename F>
void expectOnlyInputErrors(F&& load) {
  try {
    load();
  } catch (const sim::ConfigError&) {
  } catch (const render::SceneError&) {
  } catch (const sim::ScenarioError&) {
  } catch (const estimator::LogError&) {
  }
}

}  // namespace tunnelsim::fuzz
