#pragma once
#include <string>
#include <vector>

namespace tunnelsim::tools {
/// Runs the Google Benchmark suite of the pipeline's stages on the scenario `config_path`;
/// `args` are passed to Google Benchmark (e.g. --benchmark_filter=...). Returns an exit code.
int runBenchmarks(const std::string& config_path, std::vector<std::string> args);
}  // namespace tunnelsim::tools
