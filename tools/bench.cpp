#include "tools/bench.hpp"

#include <benchmark/benchmark.h>

#include "estimator/estimators.hpp"
#include "sim/config.hpp"
#include "sim/px4flow.hpp"
#include "sim/px4flow_i2c.hpp"
#include "sim/random.hpp"

namespace tunnelsim::tools {
namespace {

/// Scenario shared by the benchmarks, built once.
sim::Scenario* g_scenario = nullptr;

/// Two consecutive sensor frames of the scenario.
std::pair<cv::Mat, cv::Mat> framePair() {
  const double dt = 1.0 / g_scenario->config().module.camera.frame_rate_hz;
  return {g_scenario->view(1.0).frame, g_scenario->view(1.0 + dt).frame};
}

void BM_RenderNativeWindow(benchmark::State& state) {
  double t = 1.0;
  for (auto _ : state) {
    auto v = g_scenario->view(t);
    benchmark::DoNotOptimize(v.native.radiance.data);
    t += 0.0025;
  }
}

void BM_CameraCapture(benchmark::State& state) {
  const cv::Mat radiance = g_scenario->view(1.0).native.radiance;
  cv::RNG rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(g_scenario->camera().capture(radiance, rng).data);
}

void BM_Px4FlowComputeFlow(benchmark::State& state) {
  auto [a, b] = framePair();
  const sim::Px4FlowOptions options = g_scenario->config().module.flow.px4flow;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), {}, 2500, options));
  }
}

void BM_KltFlow(benchmark::State& state) {
  auto [a, b] = framePair();
  for (auto _ : state) {
    sim::KltFlow klt(g_scenario->config().module.flow.klt);
    klt.process(a, {}, 2500);
    benchmark::DoNotOptimize(klt.process(b, {}, 2500));
  }
}

void BM_IntegralAccumulator(benchmark::State& state) {
  sim::IntegralAccumulator acc;
  uint32_t t = 0;
  for (auto _ : state) {
    acc.onFrame(t += 2500, {0.8f, -0.1f, 255}, {});
    if (t % 100000 == 0) benchmark::DoNotOptimize(acc.read());
  }
}

void BM_PredictionEstimator(benchmark::State& state) {
  estimator::PredictionEstimator p;
  estimator::Readout r;
  r.range_raw_cm = 187;
  r.integration_timespan_us = 100000;
  int64_t t = 0;
  for (auto _ : state) {
    r.t_us = t += 100000;
    r.quality = (t / 100000) % 5 == 0 ? 0 : 200;
    r.pixel_flow_y_integral_rad = 0.05;
    benchmark::DoNotOptimize(p.update(r));
  }
}

}  // namespace

int runBenchmarks(const std::string& config_path, std::vector<std::string> args) {
  sim::ScenarioConfig config = sim::loadScenario(config_path);
  sim::Scenario scenario(config);
  g_scenario = &scenario;
  benchmark::RegisterBenchmark("render/native_window_256", BM_RenderNativeWindow)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("sim/camera_capture", BM_CameraCapture)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sim/px4flow_compute_flow", BM_Px4FlowComputeFlow)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sim/klt_flow_two_frames", BM_KltFlow)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("sim/integral_accumulator", BM_IntegralAccumulator);
  benchmark::RegisterBenchmark("estimator/prediction_update", BM_PredictionEstimator);
  std::vector<char*> argv;
  static std::string name = "tunnelsim bench";
  argv.push_back(name.data());
  for (std::string& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_scenario = nullptr;
  return 0;
}

}  // namespace tunnelsim::tools
