#include "tools/bench.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include <iostream>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "estimator/autopilot_log.hpp"
#include "estimator/px4_ulog.hpp"
#include "estimator/estimators.hpp"
#include "estimator/score.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "render/gl_workspace.hpp"
#include "sim/run/scenario.hpp"
#include "sim/module/lens.hpp"
#include "sim/module/module_options.hpp"
#include "sim/module/pmw3901.hpp"
#include "sim/module/px4flow.hpp"
#include "sim/module/px4flow_i2c.hpp"
#include "sim/random.hpp"
#include "tools/helper_process.hpp"

namespace tunnelsim::tools {
namespace {

/// The scenario under LEDs (lit), without module lights (dark), and with no light at all but
/// the ambient (unlit: the tunnel lamps off too); and the sewer's views as configs/dtss.yaml
/// renders them (the water, the wall, the crown); built once.
struct Scenarios {
  std::unique_ptr<sim::Scenario> lit, dark, unlit;
  sim::ScenarioConfig config;  ///< the benchmarked scenario as loaded
  std::unique_ptr<sim::Scenario> water, wall, crown;
  sim::ScenarioConfig sewer;  ///< configs/dtss_flight.yaml as loaded
};
Scenarios* g = nullptr;

/// Two consecutive sensor frames of a settled scenario.
std::pair<cv::Mat, cv::Mat> framePair(sim::Scenario& s) {
  const double dt = 1.0 / s.config().module.camera.frame_rate_hz;
  const cv::Mat a = s.view(1.0, 40).frame;
  return {a, s.view(1.0 + dt).frame};
}

/// Frames along the trajectory from 1 s on, a frame period apart; `turn` turns each pose (an
/// oblique view of what the path faces).
void renderFrames(benchmark::State& state, sim::Scenario& s,
                  const Eigen::Matrix3d& turn = Eigen::Matrix3d::Identity()) {
  s.view(1.0, 40);  // exposure settled, programs compiled
  render::RenderedView view;
  double t = 1.0;
  for (auto _ : state) {
    Eigen::Isometry3d T = s.trajectory().T_world_camera(t);
    T.linear() = T.linear() * turn;
    s.renderer().render(T, s.lights().at(T), view, t);
    benchmark::DoNotOptimize(view.radiance.data);
    t += 0.0025;
  }
}
void BM_RenderLit(benchmark::State& state) { renderFrames(state, *g->lit); }
void BM_RenderDark(benchmark::State& state) { renderFrames(state, *g->dark); }
/// The same draw with no light to shade: geometry, surface cache and material, the least a
/// shaded frame of this scene costs on this GL.
void BM_RenderUnlit(benchmark::State& state) { renderFrames(state, *g->unlit); }

/// The sewer's views, flown as configs/dtss.yaml flies them.
void BM_RenderSewerWater(benchmark::State& state) { renderFrames(state, *g->water); }
void BM_RenderSewerWall(benchmark::State& state) { renderFrames(state, *g->wall); }
void BM_RenderSewerCrown(benchmark::State& state) { renderFrames(state, *g->crown); }
/// The wall seen 30° off square, looking ahead along the pipe.
void BM_RenderSewerOblique(benchmark::State& state) {
  renderFrames(state, *g->wall, Eigen::AngleAxisd(30.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix());
}

/// The OSMesa floor: clear the same targets and read them back, drawing nothing.
void BM_RenderFloor(benchmark::State& state) {
  render::RenderedView view;
  for (auto _ : state) {
    g->lit->renderer().clearAndRead(view);
    benchmark::DoNotOptimize(view.radiance.data);
  }
}

/// A whole frame of the run loop: exposure (with motion blur) and capture, as `run` does it.
void BM_ExposeAndCapture(benchmark::State& state, sim::Scenario& s) {
  s.view(1.0, 40);
  cv::RNG rng(1);
  cv::Mat frame;
  double t = 1.0;
  for (auto _ : state) {
    s.camera().capture(s.exposure().at(t).radiance, rng, frame);
    benchmark::DoNotOptimize(frame.data);
    t += 0.0025;
  }
}
void BM_FrameLit(benchmark::State& state) { BM_ExposeAndCapture(state, *g->lit); }
void BM_FrameDark(benchmark::State& state) { BM_ExposeAndCapture(state, *g->dark); }

void BM_CameraCapture(benchmark::State& state) {
  const cv::Mat radiance = g->lit->view(1.0, 40).native.radiance;
  cv::RNG rng(1);
  cv::Mat frame;
  for (auto _ : state) {
    g->lit->camera().capture(radiance, rng, frame);
    benchmark::DoNotOptimize(frame.data);
  }
}

/// The lens on the lit view: focused 40 % short of the floor (blur circles of about 4 binned
/// pixels, 16 samples at the default 4 samples a binned pixel) and the cos⁴ fall-off; `samples`
/// per binned pixel (1: a batch's draw, the view area-averaged to it).
void BM_Lens(benchmark::State& state, int samples) {
  const sim::Scenario& s = *g->lit;
  const render::RenderedView view = g->lit->view(1.0, 40).native;
  sim::CameraOptions camera = s.config().module.camera;
  camera.focus_m = 0.6 * view.depth_m.at<float>(view.depth_m.rows / 2, view.depth_m.cols / 2);
  camera.natural_vignetting = true;
  const int side = view.radiance.rows * samples / camera.render_samples_per_binned_px;
  cv::Mat radiance, depth, work;
  cv::resize(view.radiance, radiance, cv::Size(side, side), 0, 0, cv::INTER_AREA);
  cv::resize(view.depth_m, depth, cv::Size(side, side), 0, 0, cv::INTER_AREA);
  sim::LensOptics lens(camera, render::Intrinsics::centred(side, s.camera().binnedFocalPx() * samples), samples);
  for (auto _ : state) {
    radiance.copyTo(work);
    lens.apply(work, depth);
    benchmark::DoNotOptimize(work.data);
  }
}
void BM_LensNative(benchmark::State& state) { BM_Lens(state, 4); }
void BM_LensBatch(benchmark::State& state) { BM_Lens(state, 1); }

/// The camera's floor: one pass over the radiance samples and the 64×64 noise draws, the
/// least any capture must do.
void BM_CameraFloor(benchmark::State& state) {
  const cv::Mat radiance = g->lit->view(1.0, 40).native.radiance;
  cv::RNG rng(1);
  std::vector<float> noise(64 * 64);
  for (auto _ : state) {
    sim::NormalTable::instance().fill(noise.data(), int(noise.size()), [&] { return unsigned(rng); });
    const float* r = radiance.ptr<float>();
    benchmark::DoNotOptimize(std::accumulate(r, r + radiance.total(), 0.0f) + noise[0]);
  }
}

void px4flow(benchmark::State& state, sim::Px4FlowKernel kernel) {
  auto [a, b] = framePair(*g->lit);
  const sim::Px4FlowOptions options = g->lit->config().module.flow.px4flow;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::px4flowComputeFlow(a.ptr<uint8_t>(), b.ptr<uint8_t>(), {}, 2500, options,
                                                     nullptr, kernel));
  }
  state.SetLabel(sim::px4flowKernelName(sim::px4flowResolveKernel(kernel, options)));
}
void BM_Px4FlowBest(benchmark::State& state) { px4flow(state, sim::Px4FlowKernel::Best); }
void BM_Px4FlowScalar(benchmark::State& state) { px4flow(state, sim::Px4FlowKernel::Scalar); }

void BM_KltFlow(benchmark::State& state) {
  auto [a, b] = framePair(*g->lit);
  for (auto _ : state) {
    sim::KltFlow klt(g->lit->config().module.flow.klt);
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

/// A short run's set-up, to its first frame: the scene, the renderer, the programs its lights
/// need and the surface cache's first bake. `kept`: as a batch worker pays it from its second
/// run on, its GL context, programs and cache targets kept (render::GlWorkspace); else as a
/// run alone pays it, all made anew.
void BM_RunSetup(benchmark::State& state, bool kept) {
  sim::ScenarioConfig config = g->config;
  config.trajectory.distance_m = 0.05;
  std::optional<render::GlWorkspace> workspace;
  if (kept) {
    workspace.emplace();
    sim::Scenario(config, &*workspace).exposure().at(0.01);  // the worker's first run
  }
  for (auto _ : state) {
    sim::Scenario s(config, kept ? &*workspace : nullptr);
    benchmark::DoNotOptimize(s.exposure().at(0.01).radiance.data);
  }
}
void BM_RunSetupFresh(benchmark::State& state) { BM_RunSetup(state, false); }
void BM_RunSetupInWorker(benchmark::State& state) { BM_RunSetup(state, true); }

/// A whole short run (0.25 m of the benchmarked walk, in a worker's GL workspaces): the module's
/// own PX4Flow, a PMW3901 in its place, or the PX4Flow with a second one on the ceiling.
void BM_ShortRun(benchmark::State& state, const std::string& module) {
  sim::ScenarioConfig config = g->config;
  config.trajectory.distance_m = 0.25;
  if (module == "pmw3901") config.module.flow.method = sim::FlowMethodKind::Pmw3901;
  if (module == "second_sensor") {
    sim::ExtraSensorOptions crown;
    crown.facing = sim::Facing::Ceiling;
    crown.camera = config.module.camera;
    config.module.extra_sensors["crown"] = crown;
  }
  render::GlWorkspaces workspaces;
  for (auto _ : state) {
    sim::Scenario s(config, workspaces);
    benchmark::DoNotOptimize(s.run().log.size());
  }
}

/// One flight of configs/design_dtss.yaml's recommendation (LEDs and the laser at 1200 lm, the
/// wall from 1.5 m) at a design search's screening or confirming length: what one run of an
/// evaluation costs at each fidelity.
void BM_SewerFlight(benchmark::State& state, double distance_m) {
  sim::ScenarioConfig config = g->sewer;
  config.trajectory.facing = sim::Facing::LeftWall;
  config.trajectory.distance_m = distance_m;
  config.module.lighting = sim::LightingPreset::LedsAndStructuredLight;
  config.module.leds.flux_lm = 1200;
  render::GlWorkspaces workspaces;
  for (auto _ : state) {
    sim::Scenario s(config, workspaces);
    benchmark::DoNotOptimize(s.run().log.size());
  }
}

/// The PMW3901's chip on one frame: its features, the ±3 pixel search and the sub-pixel steps.
void BM_Pmw3901Frame(benchmark::State& state) {
  sim::Pmw3901 chip(sim::Pmw3901Options{});
  cv::Mat a(35, 35, CV_8U), b;
  cv::RNG rng(1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(a, a, cv::Size(0, 0), 1.2);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 0.4, 0, 1, 0.2);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(chip.onFrame(++i % 2 ? a : b, 1e-3, 1.0 / 126, 1.0).features);
}

/// The scene alone: geometry and its index built from the scene options.
void BM_SceneBuild(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(render::buildScene(g->config.scene).vertices().data());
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

/// A 50 m walk's log at the module's 10 Hz: 1,000 readouts, one in five dark, with the
/// accelerometer's columns; and its truth.
struct WalkLog {
  estimator::SensorLog log;
  estimator::ReferenceTrack truth;
  WalkLog() {
    for (int k = 1; k <= 1000; ++k) {
      estimator::Readout r;
      r.t_us = k * 100000;
      r.range_raw_cm = 187;
      r.quality = k % 5 == 0 ? 30 : 200;
      r.integration_timespan_us = k % 5 == 0 ? 10000 : 100000;
      r.pixel_flow_y_integral_rad = 0.05 + 0.01 * std::sin(k * 0.3);
      r.imu_samples = 50;
      r.imu_dv_x_mps = 0.02 * std::cos(k * 0.3);
      log.push_back(r);
      truth.t_us.push_back(r.t_us);
      truth.distance_m.push_back(0.05 * k);
    }
  }
};

/// The worked examples of the user's own estimator (examples/), each the paper's standard: as a
/// C++ program and a Python one over the pipe, and as a plug-in. Named as estimators.external is.
estimator::EstimatorsOptions withExamples() {
  estimator::EstimatorsOptions o;
  o.external["pipe_cpp"].command = {TUNNELSIM_STANDARD_PIPE};
  o.external["pipe_python"].command = {"/usr/bin/python3", cli::projectFile("examples/python/standard.py")};
  o.external["plugin"].plugin = TUNNELSIM_STANDARD_PLUGIN;
  return o;
}

/// withExamples(), or nothing with the benchmark skipped when `name`'s example is not where the
/// build put it (an installed tunnelsim). Made once per benchmark: it looks for files.
std::optional<estimator::EstimatorsOptions> benchOptions(benchmark::State& state, const std::string& name) {
  estimator::EstimatorsOptions o = withExamples();
  if (const auto e = o.external.find(name); e != o.external.end()) {
    const std::string file = e->second.plugin.empty() ? e->second.command.back() : e->second.plugin;
    if (!std::filesystem::exists(file)) {
      state.SkipWithError(("the example is not built here: " + file).c_str());
      return std::nullopt;
    }
  }
  return o;
}

/// One estimator's update, readout by readout.
void BM_EstimatorUpdate(benchmark::State& state, const std::string& name) {
  const WalkLog walk;
  const auto options = benchOptions(state, name);
  if (!options) return;
  auto e = estimator::makeEstimator(name, *options);
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(e->update(walk.log[k++ % walk.log.size()]));
  state.SetItemsProcessed(state.iterations());
}

/// 100 s of a flow sensor read at 400 Hz, with its lidar and accelerometer: 40,000 readouts.
estimator::SensorLog benchFlight() {
  estimator::SensorLog log(40000);
  for (size_t k = 0; k < log.size(); ++k) {
    estimator::Readout& r = log[k];
    r.t_us = 2500 * int64_t(k + 1);
    r.pixel_flow_x_integral_rad = 0.01, r.integration_timespan_us = 2500, r.quality = 200, r.range_raw_cm = 250;
    r.imu_samples = 1, r.imu_dv_z_mps = -0.0245;
  }
  return log;
}

/// That flight as PX4 logs it (estimator::writePx4ULog), read: the container alone, and on to
/// readouts. bytes/s is the file's size.
void BM_ULogRead(benchmark::State& state, bool to_readouts) {
  std::ostringstream out;
  estimator::writePx4ULog(out, benchFlight(), {}, {}, "bench");
  const std::string bytes = out.str();
  for (auto _ : state) {
    const estimator::ULogFile file = estimator::readULog(bytes, "bench.ulg");
    if (to_readouts) benchmark::DoNotOptimize(estimator::fromULog(file).size());
    else benchmark::DoNotOptimize(file.topics.size());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}

/// That flight as ArduPilot logs it (OF, RFND, IMU a readout), read the same two ways.
void BM_DataFlashRead(benchmark::State& state, bool to_readouts) {
  std::ostringstream out;
  estimator::DataFlashWriter w(out);
  w.format(105, "OF", "QBffff", "TimeUS,Qual,flowX,flowY,bodyX,bodyY");
  w.format(106, "RFND", "QBfBBb", "TimeUS,Instance,Dist,Stat,Orient,Quality");
  w.format(107, "IMU", "QBffffff", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ");
  for (const estimator::Readout& r : benchFlight()) {
    const uint64_t t = uint64_t(r.t_us);
    w.write(106, estimator::PackedBytes().u64(t).u8(0).f32(1.675f).u8(4).u8(25).i8(-1).bytes());
    w.write(107, estimator::PackedBytes().u64(t).u8(0).f32(0).f32(0).f32(0).f32(0).f32(0).f32(-9.8f).bytes());
    w.write(105, estimator::PackedBytes().u64(t).u8(200).f32(4).f32(0).f32(0).f32(0).bytes());
  }
  const std::string bytes = out.str();
  for (auto _ : state) {
    const estimator::DataFlashFile file = estimator::readDataFlash(bytes, "bench.bin");
    if (to_readouts) benchmark::DoNotOptimize(estimator::fromDataFlash(file).size());
    else benchmark::DoNotOptimize(file.messages.size());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}

/// What `tune` does per setting and run: a fresh estimator over a whole 1,000-readout log,
/// scored against its truth. items/s is estimator evaluations a second.
void BM_TuneEvaluation(benchmark::State& state, const std::string& name) {
  const WalkLog walk;
  const auto options = benchOptions(state, name);
  if (!options) return;
  for (auto _ : state) {
    auto e = estimator::makeEstimator(name, *options);
    benchmark::DoNotOptimize(estimator::score(estimator::runEstimator(*e, walk.log), walk.truth));
  }
  state.SetItemsProcessed(state.iterations());
}

/// Console output as usual, and each run's time kept for the floor table.
class Recorder : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // With --benchmark_repetitions a stage's time is its median (reported after its repetitions).
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      times_us[r.run_name.function_name] = r.GetAdjustedRealTime() * unitToUs(r.time_unit);  // no "/iterations:N"
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times_us;

 private:
  static double unitToUs(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1e-3;
      case benchmark::kMicrosecond: return 1.0;
      case benchmark::kMillisecond: return 1e3;
      case benchmark::kSecond: return 1e6;
    }
    return 1.0;
  }
};

/// stage, its benchmark, the floor it is measured against, and the goal as a ratio.
struct FloorRow {
  const char* stage;
  const char* bench;
  const char* floor;
};
constexpr FloorRow kFloorRows[] = {
    {"render, lit (floor + LEDs)", "render/lit", "render/floor_clear_readback"},
    {"render, lit, walking 9 m (bakes included)", "render/lit_walk", "render/floor_clear_readback"},
    {"render, dark (lamps only)", "render/dark", "render/floor_clear_readback"},
    {"render, unlit (ambient only)", "render/unlit", "render/floor_clear_readback"},
    {"render, lit, against the unlit draw", "render/lit", "render/unlit"},
    {"render, dark, against the unlit draw", "render/dark", "render/unlit"},
    {"frame, lit: render + blur + capture", "frame/lit", "render/floor_clear_readback"},
    {"frame, dark: render + blur + capture", "frame/dark", "render/floor_clear_readback"},
    {"camera capture", "sim/camera_capture", "sim/camera_floor"},
    {"lens: defocus + vignetting, every native pixel, against the lit render", "sim/lens_native", "render/lit"},
    {"lens: defocus + vignetting, a batch's draw, against the lit render", "sim/lens_batch", "render/lit"},
    {"PX4Flow compute_flow (best kernel)", "sim/px4flow_compute_flow", "sim/px4flow_compute_flow_scalar"},
    {"a short run's set-up in a batch worker", "run/setup_in_worker", "run/setup_fresh"},
    {"sewer: the water, against the flat floor", "render/sewer_water", "render/lit"},
    {"sewer: the wall, against the flat floor", "render/sewer_wall", "render/lit"},
    {"sewer: the crown, against the flat floor", "render/sewer_crown", "render/lit"},
    {"sewer: the wall 30° off square, against the flat floor", "render/sewer_oblique", "render/lit"},
};

void printFloorTable(const std::map<std::string, double>& t) {
  std::cout << "\n| stage | time (µs) | floor | floor (µs) | ratio |\n|---|---|---|---|---|\n";
  for (const FloorRow& row : kFloorRows) {
    auto b = t.find(row.bench), f = t.find(row.floor);
    if (b == t.end() || f == t.end()) continue;
    std::cout << fmt::format("| {} | {:.1f} | {} | {:.1f} | {:.2f} |\n", row.stage, b->second, row.floor,
                             f->second, b->second / f->second);
  }
}

}  // namespace

int runBenchmarks(const std::string& config_path, std::vector<std::string> args) {
  sim::ScenarioConfig lit = sim::loadScenario(config_path);
  sim::ScenarioConfig dark = lit;
  lit.module.lighting = sim::LightingPreset::Leds;
  dark.module.lighting = sim::LightingPreset::NoLeds;
  sim::ScenarioConfig unlit = dark;
  unlit.scene.lamps.spacing_m = 0.0;
  const sim::ScenarioConfig sewer = sim::loadScenario(cli::projectFile("configs/dtss_flight.yaml"));
  auto facing = [&](sim::Facing f) {
    sim::ScenarioConfig c = sewer;
    c.trajectory.facing = f;
    return std::make_unique<sim::Scenario>(c);
  };
  Scenarios scenarios{std::make_unique<sim::Scenario>(lit),
                      std::make_unique<sim::Scenario>(dark),
                      std::make_unique<sim::Scenario>(unlit),
                      lit,
                      facing(sim::Facing::Floor),
                      facing(sim::Facing::LeftWall),
                      facing(sim::Facing::Ceiling),
                      sewer};
  g = &scenarios;
  using benchmark::RegisterBenchmark;
  RegisterBenchmark("render/floor_clear_readback", BM_RenderFloor)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/lit", BM_RenderLit)->Unit(benchmark::kMicrosecond);
  // The same over 8,000 frames (20 s, 9 m of the field's walk): the surface cache's bakes, one
  // every 3.3 m of it, share the time as they do in a run.
  RegisterBenchmark("render/lit_walk", BM_RenderLit)->Unit(benchmark::kMicrosecond)->Iterations(8000);
  RegisterBenchmark("render/dark", BM_RenderDark)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/unlit", BM_RenderUnlit)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/sewer_water", BM_RenderSewerWater)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/sewer_wall", BM_RenderSewerWall)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/sewer_crown", BM_RenderSewerCrown)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("render/sewer_oblique", BM_RenderSewerOblique)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("frame/lit", BM_FrameLit)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("frame/dark", BM_FrameDark)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("run/setup_fresh", BM_RunSetupFresh)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("run/setup_in_worker", BM_RunSetupInWorker)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("run/scene_build", BM_SceneBuild)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("run/quarter_metre", BM_ShortRun, std::string("px4flow"))->Unit(benchmark::kMillisecond);
  RegisterBenchmark("run/quarter_metre_pmw3901", BM_ShortRun, std::string("pmw3901"))->Unit(benchmark::kMillisecond);
  RegisterBenchmark("run/quarter_metre_second_sensor", BM_ShortRun, std::string("second_sensor"))
      ->Unit(benchmark::kMillisecond);
  RegisterBenchmark("design/sewer_flight_4m_screen", BM_SewerFlight, 4.0)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("design/sewer_flight_12m_confirm", BM_SewerFlight, 12.0)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("sim/camera_floor", BM_CameraFloor)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/camera_capture", BM_CameraCapture)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/lens_native", BM_LensNative)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/lens_batch", BM_LensBatch)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/px4flow_compute_flow_scalar", BM_Px4FlowScalar)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/px4flow_compute_flow", BM_Px4FlowBest)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/klt_flow_two_frames", BM_KltFlow)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/pmw3901_frame", BM_Pmw3901Frame)->Unit(benchmark::kMicrosecond);
  RegisterBenchmark("sim/integral_accumulator", BM_IntegralAccumulator);
  RegisterBenchmark("estimator/prediction_update", BM_PredictionEstimator);
  RegisterBenchmark("estimator/ulog_read_container", BM_ULogRead, false)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("estimator/ulog_read_to_readouts", BM_ULogRead, true)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("estimator/dataflash_read_container", BM_DataFlashRead, false)->Unit(benchmark::kMillisecond);
  RegisterBenchmark("estimator/dataflash_read_to_readouts", BM_DataFlashRead, true)->Unit(benchmark::kMillisecond);
  for (const char* name : {"standard", "hold_last", "imu_prediction", "kalman", "plugin", "pipe_cpp", "pipe_python"}) {
    RegisterBenchmark(fmt::format("estimator/{}_update", name).c_str(), BM_EstimatorUpdate, std::string(name));
  }
  for (const char* name : {"standard", "prediction", "kalman", "plugin", "pipe_cpp", "pipe_python"}) {
    RegisterBenchmark(fmt::format("tune/evaluation_{}_1000_readouts", name).c_str(), BM_TuneEvaluation, std::string(name))
        ->Unit(benchmark::kMicrosecond);
  }
  std::vector<char*> argv;
  static std::string name = "tunnelsim bench";
  argv.push_back(name.data());
  for (std::string& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  Recorder recorder;
  benchmark::RunSpecifiedBenchmarks(&recorder);
  benchmark::Shutdown();
  printFloorTable(recorder.times_us);
  g = nullptr;
  return 0;
}

}  // namespace tunnelsim::tools
