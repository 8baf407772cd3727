#include "tools/commands.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>
#include <opencv2/imgcodecs.hpp>

#include "estimator/autopilot_log.hpp"
#include "estimator/estimators.hpp"
#include "estimator/mavlink.hpp"
#include "estimator/sensor_log.hpp"
#include "render/scene_export.hpp"
#include "sim/config/config_reference.hpp"
#include "sim/config/flight_header.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/run/contact_sheet.hpp"
#include "sim/run/run_cost.hpp"
#include "sim/run/run_output.hpp"
#include "sim/run/scenario.hpp"
#include "tools/bench.hpp"
#include "tools/udp_sender.hpp"

namespace tunnelsim::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kSettleFrames = 200;  // frames for AEC/AGC to settle (as the contact sheet does)

void printSummary(const sim::RunResult& r, double wall_s) {
  fmt::print("truth {:.3f} m over {} readouts, {} frames; mean quality {:.1f}, valid readouts {:.1f} %, "
             "rotation {:.1f} % of the flow\n",
             r.truth_distance_m, r.log.size(), r.times.frames, r.flow.mean_quality,
             100 * r.flow.valid_readout_fraction, 100 * r.flow.rotation_share);
  for (const auto& [name, s] : r.scores) fmt::print("{}", scoreLine(name, s));
  const double f = std::max<int64_t>(r.times.frames, 1);
  fmt::print("per frame: render {:.3f} ms, camera {:.3f} ms, flow {:.3f} ms, rest {:.3f} ms; wall {:.1f} s\n",
             1e3 * r.times.render_s / f, 1e3 * r.times.camera_s / f, 1e3 * r.times.flow_s / f,
             1e3 * r.times.other_s / f, wall_s);
}

void writePng(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
}

/// The firmware's tiles over the frame at T, matched against the next frame.
void writeTiles(sim::Scenario& scenario, const sim::Scenario::SensorView& view, double time_s, const std::string& path) {
  sim::Px4FlowDetail detail;
  const sim::FlowOutput flow = sim::flowToNextFrame(scenario, view, time_s, &detail);
  writePng(path, sim::drawTiles(view.frame, detail));
  fmt::print("wrote {} (the firmware's tiles against the next frame: {} of 25 pass the feature check, {} accepted; "
             "quality {}, flow {:.2f}, {:.2f} px)\n",
             path, detail.featuredCount(), detail.meancount, flow.quality, flow.flow_x_px, flow.flow_y_px);
}

struct RenderOptions {
  std::string scenario, out, raw, tiles, sheet;
  double time_s = 1.0;
  std::optional<uint64_t> seed;
};

int renderFrame(const RenderOptions& o) {
  const sim::ScenarioConfig config = loadConfig(o.scenario, o.seed);
  sim::Scenario scenario(config);
  if (o.time_s < 0 || o.time_s > scenario.duration_s()) {
    throw UsageError(fmt::format("--time {} is outside the scenario's 0 .. {:.3f} s", o.time_s, scenario.duration_s()));
  }
  // The exposure a run has at T: AEC/AGC settled on what the camera sees there (its loop closes
  // 1/4 of the error a frame, so a run's exposure at T is the settled one at T's pose).
  const sim::Scenario::SensorView view = scenario.view(o.time_s, kSettleFrames);
  for (const std::string& file : {o.out, o.raw, o.tiles}) {
    if (!file.empty() && fs::path(file).has_parent_path()) fs::create_directories(fs::path(file).parent_path());
  }
  if (!o.out.empty()) {
    writePng(o.out, view.frame);
    fmt::print("wrote {} ({}x{} 8-bit, what the flow sensor sees at t = {} s)\n", o.out, view.frame.cols,
               view.frame.rows, o.time_s);
  }
  if (!o.raw.empty()) {
    // Full scale = the radiance that fills a native pixel's well in one exposure.
    const double full_scale = scenario.camera().options().full_well_e / scenario.camera().electronsPerRadiance();
    cv::Mat raw16;
    view.native.radiance.convertTo(raw16, CV_16U, 65535.0 / full_scale);
    writePng(o.raw, raw16);
    fmt::print("wrote {} ({}x{} 16-bit radiance, 65535 = {:.4g} W/m²/sr)\n", o.raw, raw16.cols, raw16.rows,
               full_scale);
  }
  if (!o.tiles.empty()) writeTiles(scenario, view, o.time_s, o.tiles);
  return 0;
}

int renderSheet(const RenderOptions& o) {
  const std::vector<sim::SheetCell> cells = sim::sheetCells(loadConfig(o.scenario, o.seed), o.time_s);
  fs::create_directories(o.sheet);
  const std::string path = (fs::path(o.sheet) / "contact_sheet.png").string();
  const std::string tiles_path = (fs::path(o.sheet) / "tiles_sheet.png").string();
  writePng(path, sim::composeSheet(cells));
  writePng(tiles_path, sim::composeTileSheet(cells));
  for (const sim::SheetCell& c : cells) {
    fmt::print("{:<10} {:<24} quality {:3d}  exposure {:.3f} ms  gain {:.2f}\n", c.surface, c.lighting, c.quality,
               c.exposure_s * 1e3, c.gain);
  }
  fmt::print("wrote {} and {}\n", path, tiles_path);
  return 0;
}


Subcommand addRun(CLI::App& app) {
  struct Options {
    std::string scenario, out;
    std::optional<uint64_t> seed;
    bool no_limits = false, ulog = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario, write log.csv, truth.csv, result.json");
  run->add_option("scenario", o->scenario, "scenario YAML")->required();
  run->add_option("--out", o->out, "output folder")->required();
  run->add_option("--seed", o->seed, "override the scenario seed");
  run->add_flag("--no-limits", o->no_limits, "run even if the estimate exceeds a day or 8 GB");
  run->add_flag("--ulog", o->ulog,
                "also write flight.ulg: the sensor stream as PX4 logs it (sensor_optical_flow, distance_sensor, "
                "sensor_combined, and the camera's pose as vehicle_local_position_groundtruth and vehicle_attitude_groundtruth), "
                "for Flight Review, PlotJuggler, pyulog, replay and carrier: recorded");
  return {run, [o] {
            const sim::ScenarioConfig config = loadConfig(o->scenario, o->seed);
            if (const std::string why = sim::exceedsLimits(sim::estimateRun(config), {}); !why.empty() && !o->no_limits) {
              throw UsageError(fmt::format("{}: {}", o->scenario, why));
            }
            const auto start = std::chrono::steady_clock::now();
            sim::Scenario scenario(config);
            const sim::RunResult result = scenario.run();
            sim::writeRunOutputs(o->out, config, result, {.frame = {}, .ulog_truth = o->ulog ? scenario.poses() : std::vector<sim::PoseSample>{}});
            printSummary(result, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
            fmt::print("wrote {}/{{log.csv,truth.csv,estimates.csv,result.json{}}}\n", o->out, o->ulog ? ",flight.ulg" : "");
            return 0;
          }};
}

Subcommand addRender(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand("render", "Write the 64x64 frame the PX4Flow sees at a time");
  render->add_option("scenario", o->scenario, "scenario YAML")->required();
  render->add_option("--time", o->time_s, "time in seconds (default 1)");
  render->add_option("--out", o->out, "8-bit 64x64 PNG");
  render->add_option("--raw", o->raw, "16-bit 256x256 radiance PNG");
  render->add_option("--tiles", o->tiles,
                     "the frame x8 with the firmware's 25 tiles: what passed the feature check, what matched");
  render->add_option("--sheet", o->sheet,
                     "folder for contact_sheet.png and tiles_sheet.png: every surface x lighting preset");
  render->add_option("--seed", o->seed, "override the scenario seed");
  return {render, [o] {
            if (!o->sheet.empty()) return renderSheet(*o);
            if (o->out.empty() && o->raw.empty() && o->tiles.empty()) {
              throw UsageError("render: give --out, --raw, --tiles or --sheet");
            }
            return renderFrame(*o);
          }};
}

Subcommand addConfig(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::optional<uint64_t> seed;
    bool reference = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* config = app.add_subcommand("config", "Print the resolved scenario with every default, or the reference of every key");
  config->add_option("scenario", o->scenario, "scenario YAML");
  config->add_option("--seed", o->seed, "override the scenario seed");
  config->add_flag("--reference", o->reference,
                   "print the configuration reference (docs/configuration.md): every key, its default and bounds");
  return {config, [o] {
            if (o->reference) {
              std::cout << sim::configurationReference();
              return 0;
            }
            if (o->scenario.empty()) throw UsageError("config: give a scenario, or --reference");
            std::cout << sim::dumpScenario(loadConfig(o->scenario, o->seed));
            return 0;
          }};
}

Subcommand addReplay(CLI::App& app) {
  struct Options {
    std::string log, truth, config;
    std::vector<std::string> sensors;
    std::optional<double> distance;
    bool skip_bad_rows = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* replay = app.add_subcommand("replay", "Run the estimators on a log (simulated or recorded)");
  replay->add_option("log", o->log, "the module's log.csv, a PX4 ULog or an ArduPilot DataFlash log, told apart by content")
      ->required();
  replay->add_option("--truth", o->truth, "truth.csv to score against");
  replay->add_option("--distance", o->distance, "the distance the flight covered (m), measured by hand, to score the final estimate against")
      ->check(CLI::PositiveNumber)
      ->excludes("--truth");
  replay->add_option("--sensor", o->sensors,
                     "an extra sensor's log (a run's log_<name>.csv), fused with the module's own; repeat for each, "
                     "in name order");
  replay->add_option("--config", o->config, "scenario YAML, or a best.yaml, whose estimator options to use");
  replay->add_flag("--skip-bad-rows", o->skip_bad_rows,
                   "drop rows with values the module cannot write (counted on stderr) instead of failing");
  return {replay, [o] {
            estimator::LogReadReport read;
            // A module CSV, a ULog or a DataFlash log, by content; the log's own ground truth scores it
            // when neither --truth nor --distance is given.
            estimator::FlightLog flight = estimator::readFlightLogFile(o->log, {o->skip_bad_rows}, &read);
            const estimator::SensorLog& log = flight.log;
            std::vector<estimator::SensorLog> extra;
            for (const std::string& path : o->sensors) extra.push_back(estimator::readLogFile(path, {o->skip_bad_rows}, &read));
            if (read.skipped_rows > 0) {
              std::cerr << fmt::format("skipped {} row(s) the module could not have written; the first: {}\n",
                                       read.skipped_rows, read.first_skipped);
            }
            sim::EstimatorsOptions options;
            if (!o->config.empty()) options = sim::loadEstimators(o->config);
            const auto tracks = estimator::runEstimators(options, log, extra);
            std::optional<estimator::ReferenceTrack> reference = std::move(flight.truth);
            if (!o->truth.empty()) reference = estimator::readReferenceFile(o->truth);
            fmt::print("{} readouts from {}\n", log.size(), o->log);
            for (const auto& [name, track] : tracks) {
              const double final_m = track.distance_m.empty() ? 0.0 : track.distance_m.back();
              if (o->distance) {
                fmt::print("  {:<31} {:8.3f} m  error {:+7.3f} m ({:+6.2f} %) against the given {:.3f} m\n", name, final_m,
                           final_m - *o->distance, 100 * (final_m - *o->distance) / *o->distance, *o->distance);
              } else if (reference) {
                fmt::print("{}", scoreLine(name, estimator::score(track, *reference)));
              } else {
                fmt::print("  {:<31} {:8.3f} m\n", name, final_m);
              }
            }
            return 0;
          }};
}

Subcommand addStream(CLI::App& app) {
  struct Options {
    std::string log, to = "127.0.0.1:14550", config;
    double speed = 1;
    int system_id = 1, component_id = 158;
  };
  auto o = std::make_shared<Options>();
  CLI::App* stream = app.add_subcommand(
      "stream", "Send a log's readouts as MAVLink 2 OPTICAL_FLOW_RAD and DISTANCE_SENSOR over UDP, at the sensor's rate");
  stream->add_option("log", o->log, "the module's log.csv, a PX4 ULog or an ArduPilot DataFlash log")->required();
  stream->add_option("--to", o->to, "where to send, HOST:PORT (IPv4); it listens on nothing")->capture_default_str();
  stream->add_option("--speed", o->speed, "time's pace: 1 as logged, 2 twice as fast, 0 as fast as it can send")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  stream->add_option("--config", o->config, "scenario YAML whose lidar calibration (estimators.standard) to use");
  stream->add_option("--system-id", o->system_id, "MAVLink system id")->check(CLI::Range(1, 255))->capture_default_str();
  stream->add_option("--component-id", o->component_id, "MAVLink component id")->check(CLI::Range(1, 255))->capture_default_str();
  return {stream, [o] {
            const estimator::SensorLog log = estimator::readFlightLogFile(o->log).log;
            const estimator::MeasurementOptions calibration = o->config.empty() ? estimator::MeasurementOptions{}
                                                                                 : sim::loadEstimators(o->config).standard;
            UdpSender udp(o->to);
            const estimator::MavlinkSender from{uint8_t(o->system_id), uint8_t(o->component_id)};
            const auto start = std::chrono::steady_clock::now();
            uint8_t sequence = 0;
            for (const estimator::Readout& r : log) {
              if (o->speed > 0) {
                const double since_s = (r.t_us - log.front().t_us) * 1e-6 / o->speed;
                std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(since_s)));
              }
              const double range_m = estimator::readoutRange_m(r, calibration);
              udp.send(estimator::distanceSensor(r, range_m, sequence++, from));
              udp.send(estimator::opticalFlowRad(r, range_m, sequence++, from));
            }
            fmt::print("sent {} readouts from {} to {} as {} MAVLink 2 messages\n", log.size(), o->log, o->to, 2 * log.size());
            return 0;
          }};
}

Subcommand addScene(CLI::App& app) {
  struct Options {
    std::string scene, out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* scene = app.add_subcommand("scene", "Scene tools");
  CLI::App* scene_export = scene->add_subcommand("export", "Write a scene's geometry to OBJ/glTF/PLY/STL");
  scene_export->add_option("scene", o->scene, "scene YAML (scenes/*.yaml)")->required();
  scene_export->add_option("--out", o->out, "file to write; the extension picks the format")->required();
  scene->require_subcommand(1);
  return {scene, [o] {
            render::exportScene(render::buildScene(sim::loadSceneOptions(o->scene)), o->out);
            fmt::print("wrote {}\n", o->out);
            return 0;
          }};
}

Subcommand addFlightOptions(CLI::App& app) {
  struct Options {
    std::string config, out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* flight = app.add_subcommand(
      "flight-options", "Write a scenario's or a best.yaml's estimator options as a C++ header for the flight build");
  flight->add_option("config", o->config, "scenario YAML or a tune's best.yaml")->required();
  flight->add_option("--out", o->out, "header to write (estimator_options.hpp)")->required();
  return {flight, [o] {
            sim::writeFileAtomic(o->out, sim::flightOptionsHeader(sim::loadEstimators(o->config), o->config));
            fmt::print("wrote {}\n", o->out);
            return 0;
          }};
}

Subcommand addBench(CLI::App& app) {
  auto config = std::make_shared<std::string>("configs/floor_leds.yaml");
  CLI::App* bench = app.add_subcommand("bench", "Google Benchmark of each pipeline stage");
  bench->add_option("--config", *config, "scenario YAML to benchmark on");
  bench->allow_extras();
  return {bench, [config, bench] { return tools::runBenchmarks(*config, bench->remaining()); }};
}

}  // namespace

std::vector<Subcommand> addRunCommands(CLI::App& app) {
  return {addRun(app), addRender(app), addConfig(app), addReplay(app), addStream(app), addScene(app), addFlightOptions(app), addBench(app)};
}

}  // namespace tunnelsim::cli
