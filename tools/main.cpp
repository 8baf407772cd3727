// tunnelsim: the command line. Thin: parses arguments, calls the libraries, prints, and turns
// errors into messages and exit codes (2 = bad input, 1 = failure while running).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/wait.h>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "estimator/score.hpp"
#include "render/gl_backend.hpp"
#include "render/scene_export.hpp"
#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/experiments/report.hpp"
#include "sim/experiments/check.hpp"
#include "sim/config/scenario_yaml.hpp"
#include "sim/run/contact_sheet.hpp"
#include "sim/experiments/fit.hpp"
#include "sim/config/flight_header.hpp"
#include "sim/experiments/batch_cost.hpp"
#include "sim/run/run_cost.hpp"
#include "sim/run/run_output.hpp"
#include "sim/experiments/tune.hpp"
#include "tools/bench.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tunnelsim;

constexpr int kBadInput = 2;

/// Bad input the user can fix: reported without a stack of context, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

sim::ScenarioConfig load(const std::string& path, std::optional<uint64_t> seed) {
  sim::ScenarioConfig config = sim::loadScenario(path);
  if (seed) config.seed = *seed;
  return config;
}

void printSummary(const sim::RunResult& r, double wall_s) {
  fmt::print("truth {:.3f} m over {} readouts, {} frames; mean quality {:.1f}, valid readouts {:.1f} %, "
             "rotation {:.1f} % of the flow\n",
             r.truth_distance_m, r.log.size(), r.times.frames, r.flow.mean_quality,
             100 * r.flow.valid_readout_fraction, 100 * r.flow.rotation_share);
  for (const auto& [name, s] : r.scores) {
    fmt::print("  {:<31} {:8.3f} m  error {:+7.3f} m ({:+6.2f} %)  rmse {:.3f} m\n", name, s.distance_m,
               s.error_m, s.error_pct, s.rmse_m);
  }
  const double f = std::max<int64_t>(r.times.frames, 1);
  fmt::print("per frame: render {:.3f} ms, camera {:.3f} ms, flow {:.3f} ms, rest {:.3f} ms; wall {:.1f} s\n",
             1e3 * r.times.render_s / f, 1e3 * r.times.camera_s / f, 1e3 * r.times.flow_s / f,
             1e3 * r.times.other_s / f, wall_s);
}

int cmdRun(const std::string& scenario_path, const std::string& out_dir, std::optional<uint64_t> seed,
           bool no_limits) {
  const sim::ScenarioConfig config = load(scenario_path, seed);
  if (const std::string why = sim::exceedsLimits(sim::estimateRun(config), {}); !why.empty() && !no_limits) {
    throw UsageError(fmt::format("{}: {}", scenario_path, why));
  }
  const auto start = std::chrono::steady_clock::now();
  sim::Scenario scenario(config);
  const sim::RunResult result = scenario.run();
  sim::writeRunOutputs(out_dir, config, result);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  printSummary(result, wall);
  fmt::print("wrote {}/{{log.csv,truth.csv,estimates.csv,result.json}}\n", out_dir);
  return 0;
}

constexpr int kSettleFrames = 200;  // frames for AEC/AGC to settle (as the contact sheet does)

/// The firmware's tiles over the frame at T, matched against the next frame.
void writeTiles(sim::Scenario& scenario, const sim::Scenario::SensorView& view, double time_s, const std::string& path) {
  sim::Px4FlowDetail detail;
  const sim::FlowOutput flow = sim::flowToNextFrame(scenario, view, time_s, &detail);
  if (!cv::imwrite(path, sim::drawTiles(view.frame, detail))) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
  fmt::print("wrote {} (the firmware's tiles against the next frame: {} of 25 pass the feature check, {} accepted; "
             "quality {}, flow {:.2f}, {:.2f} px)\n",
             path, detail.featuredCount(), detail.meancount, flow.quality, flow.flow_x_px, flow.flow_y_px);
}

int cmdRender(const std::string& scenario_path, double time_s, const std::string& out,
              const std::string& raw, const std::string& tiles, std::optional<uint64_t> seed) {
  const sim::ScenarioConfig config = load(scenario_path, seed);
  sim::Scenario scenario(config);
  if (time_s < 0 || time_s > scenario.duration_s()) {
    throw UsageError(fmt::format("--time {} is outside the scenario's 0 .. {:.3f} s", time_s, scenario.duration_s()));
  }
  // The exposure a run has at T: AEC/AGC settled on what the camera sees there (its loop closes
  // 1/4 of the error a frame, so a run's exposure at T is the settled one at T's pose).
  const sim::Scenario::SensorView view = scenario.view(time_s, kSettleFrames);
  for (const std::string& file : {out, raw, tiles}) {
    if (!file.empty() && fs::path(file).has_parent_path()) fs::create_directories(fs::path(file).parent_path());
  }
  if (!out.empty()) {
    if (!cv::imwrite(out, view.frame)) throw std::runtime_error(fmt::format("{}: cannot write PNG", out));
    fmt::print("wrote {} ({}x{} 8-bit, what the PX4Flow sees at t = {} s)\n", out, view.frame.cols,
               view.frame.rows, time_s);
  }
  if (!raw.empty()) {
    // Full scale = the radiance that fills a native pixel's well in one exposure.
    const double full_scale = config.module.camera.full_well_e / scenario.camera().electronsPerRadiance();
    cv::Mat raw16;
    view.native.radiance.convertTo(raw16, CV_16U, 65535.0 / full_scale);
    if (!cv::imwrite(raw, raw16)) throw std::runtime_error(fmt::format("{}: cannot write PNG", raw));
    fmt::print("wrote {} ({}x{} 16-bit radiance, 65535 = {:.4g} W/m²/sr)\n", raw, raw16.cols, raw16.rows,
               full_scale);
  }
  if (!tiles.empty()) writeTiles(scenario, view, time_s, tiles);
  return 0;
}

int cmdSheet(const std::string& scenario_path, double time_s, const std::string& dir, std::optional<uint64_t> seed) {
  const sim::ScenarioConfig config = load(scenario_path, seed);
  const std::vector<sim::SheetCell> cells = sim::sheetCells(config, time_s);
  fs::create_directories(dir);
  const std::string path = (fs::path(dir) / "contact_sheet.png").string();
  const std::string tiles_path = (fs::path(dir) / "tiles_sheet.png").string();
  if (!cv::imwrite(path, sim::composeSheet(cells))) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
  if (!cv::imwrite(tiles_path, sim::composeTileSheet(cells))) {
    throw std::runtime_error(fmt::format("{}: cannot write PNG", tiles_path));
  }
  for (const sim::SheetCell& c : cells) {
    fmt::print("{:<10} {:<24} quality {:3d}  exposure {:.3f} ms  gain {:.2f}\n", c.surface, c.lighting, c.quality,
               c.exposure_s * 1e3, c.gain);
  }
  fmt::print("wrote {} and {}\n", path, tiles_path);
  return 0;
}

std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int) { g_cancel = true; }

/// Parses "K/N".
/// --jobs, or all cores when not given.
int workerCount(int jobs) { return jobs > 0 ? jobs : int(std::max(1u, std::thread::hardware_concurrency())); }

/// SIGINT/SIGTERM set the flag that stops batches between frames.
const std::atomic<bool>* stopOnSignals() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  return &g_cancel;
}

std::pair<int, int> parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || n < 1 || k < 0 || k >= n || !in.eof()) {
    throw UsageError(fmt::format("--shard {}: expected K/N with 0 <= K < N", text));
  }
  return {k, n};
}

/// Runs tools/plot_batch with Debian's interpreter (its matplotlib); a warning if it cannot.
void plotBatch(const std::string& dir) {
  const fs::path script = fs::path(TUNNELSIM_SOURCE_DIR) / "tools" / "plot_batch";
  const std::string cmd = fmt::format("'{}' '{}'", script.string(), dir);
  const int status = std::system(cmd.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    throw sim::OutputError(fmt::format("{}/plots: cannot write the plots (tools/plot_batch said why)", dir));
  }
  if (status != 0) {
    std::cerr << "warning: plots skipped (tools/plot_batch needs /usr/bin/python3 with python3-matplotlib)\n";
  }
}

/// Tables, contact sheet and plots of a batch folder.
void summarise(const sim::BatchSpec& spec, const std::string& dir) {
  const auto runs = sim::readRuns(dir);
  const sim::BatchTables tables = sim::makeTables(spec, runs);
  if (!tables.markdown.empty()) {
    sim::writeFileAtomic((fs::path(dir) / "table.md").string(), tables.markdown);
    sim::writeFileAtomic((fs::path(dir) / "table.csv").string(), tables.csv);
    std::cout << tables.markdown;
  }
  if (const sim::Report report = sim::makeReport(spec, runs); !report.markdown.empty()) {
    sim::writeFileAtomic((fs::path(dir) / "report.md").string(), report.markdown);
    sim::writeFileAtomic((fs::path(dir) / "report.csv").string(), report.csv);
  }
  std::vector<sim::LabelledFrame> frames;
  std::vector<const nlohmann::json*> ordered;
  for (const auto& [id, j] : runs) ordered.push_back(&j);
  std::sort(ordered.begin(), ordered.end(), [](auto* a, auto* b) { return (*a)["index"] < (*b)["index"]; });
  for (const nlohmann::json* j : ordered) {
    std::string label;
    for (const auto& [axis, value] : (*j)["labels"].items()) label += (label.empty() ? "" : " ") + value.get<std::string>();
    if (j->contains("result")) label += fmt::format(" q{:.0f}", (*j)["result"]["flow"]["mean_quality"].get<double>());
    else label += " FAILED";
    const fs::path png = fs::path(dir) / "runs" / (*j)["id"].get<std::string>() / "frame.png";
    frames.push_back({label, fs::exists(png) ? cv::imread(png.string(), cv::IMREAD_GRAYSCALE) : cv::Mat()});
  }
  if (!frames.empty()) {
    // One column per value of the table's column axis, when the batch has one.
    const sim::BatchAxis* table_columns = sim::findAxis(spec, spec.table_columns);
    const int columns = table_columns ? int(table_columns->values.size()) : 4;
    sim::writeImageAtomic((fs::path(dir) / "contact_sheet.png").string(), sim::composeFrameGrid(frames, columns));
  }
  plotBatch(dir);
}

int cmdBatch(const std::string& batch_path, const std::string& out, int jobs, bool resume, const std::string& shard,
             bool no_limits) {
  const sim::BatchSpec spec = sim::loadBatch(batch_path);
  sim::BatchOptions o;
  o.out_dir = out;
  // Workers are processes (sim::BatchWorkers): llvmpipe renders one context at a time per
  // process, so threads would take turns.
  o.jobs = workerCount(jobs);
  const sim::BatchCost cost = sim::estimateBatch(spec, sim::expandBatch(spec), o.jobs);
  if (const std::string why = sim::exceedsLimits(cost, {}); !why.empty() && !no_limits) {
    throw UsageError(fmt::format("{}: {}", batch_path, why));
  }
  std::cerr << fmt::format("{}: {} runs, {} (estimated), ~{:.0f} min on {} workers\n", batch_path, cost.runs,
                           sim::describe(cost.total), cost.seconds_on_jobs / 60, o.jobs);
  o.resume = resume;
  if (!shard.empty()) std::tie(o.shard, o.shards) = parseShard(shard);
  o.cancel = stopOnSignals();
  const auto start = std::chrono::steady_clock::now();
  // On a terminal the bar redraws in place; in a log, a line every few seconds.
  const bool terminal = isatty(STDERR_FILENO);
  o.progress_interval_s = terminal ? 0.5 : 5.0;
  o.progress = [&, terminal](const sim::BatchProgress& p) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double share = p.frames_total > 0 ? double(p.frames_done) / p.frames_total : 0.0;
    const double eta = share > 0 ? elapsed / share * (1 - share) : 0;
    const int width = 30, filled = std::clamp(int(width * share), 0, width);
    std::cerr << fmt::format("{}[{}{}] {:.0f} % of ~{} frames, {}/{} runs, {} failed, {:.0f} s, ETA {:.0f} s{}",
                             terminal ? "\r" : "", std::string(filled, '#'), std::string(width - filled, '.'),
                             100 * share, p.frames_total, p.runs_done, p.runs_total, p.failed, elapsed, eta,
                             terminal ? "   " : "\n")
              << std::flush;
  };
  sim::createFolder(out);
  sim::writeFileAtomic((fs::path(out) / "batch.json").string(),
                       nlohmann::json{{"batch_file", fs::absolute(batch_path).lexically_normal().string()}}.dump(2) + "\n");
  const sim::BatchSummary s = sim::runBatch(spec, o);
  std::cerr << "\n";
  if (s.cancelled) {
    std::cerr << fmt::format("interrupted: {} runs recorded in {}/runs.jsonl; --resume goes on\n", s.done + s.skipped, out);
    return 130;
  }
  summarise(spec, out);
  fmt::print("{} runs ({} skipped as done), {} failed; wrote {}/{{runs.jsonl,table.md,table.csv,{}contact_sheet.png,plots/}}\n",
             s.total, s.skipped, s.failed, out, spec.report_algorithm_axes ? "report.md,report.csv," : "");
  return s.failed > 0 ? 1 : 0;
}

int cmdMerge(const std::vector<std::string>& dirs, const std::string& out) {
  std::map<std::string, nlohmann::json> all;
  std::string batch_file;
  for (const std::string& dir : dirs) {
    if (!fs::exists(fs::path(dir) / "runs.jsonl")) throw UsageError(fmt::format("{}: no runs.jsonl", dir));
    const auto runs = sim::readRuns(dir);
    std::ifstream meta(fs::path(dir) / "batch.json");
    if (meta && batch_file.empty()) batch_file = nlohmann::json::parse(meta).value("batch_file", "");
    for (const auto& [id, j] : runs) {
      all[id] = j;
      const fs::path from = fs::path(dir) / "runs" / id, to = fs::path(out) / "runs" / id;
      if (fs::exists(from) && fs::absolute(from) != fs::absolute(to)) {
        fs::create_directories(to.parent_path());
        fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
      }
    }
  }
  sim::writeRuns(out, all);
  fmt::print("merged {} runs from {} folders into {}/runs.jsonl\n", all.size(), dirs.size(), out);
  if (!batch_file.empty()) {
    sim::writeFileAtomic((fs::path(out) / "batch.json").string(), nlohmann::json{{"batch_file", batch_file}}.dump(2) + "\n");
    summarise(sim::loadBatch(batch_file), out);
  }
  return 0;
}

int cmdCheck(const std::string& suite_path, const std::string& out, const std::string& junit, int jobs, bool resume,
             bool no_limits) {
  const sim::CheckSuite suite = sim::loadCheckSuite(suite_path);
  const int code = cmdBatch(suite.batch.file, out, jobs, resume, "", no_limits);
  const auto outcomes = sim::evaluateChecks(suite, sim::readRuns(out));
  int failures = 0;
  for (const sim::CheckOutcome& o : outcomes) {
    fmt::print("{} {}: {}\n", o.passed ? "PASS" : "FAIL", o.name, o.message);
    failures += !o.passed;
  }
  if (!junit.empty()) sim::writeFileAtomic(junit, sim::junitXml(suite, outcomes));
  fmt::print("{} passed, {} failed\n", outcomes.size() - failures, failures);
  return failures > 0 || code != 0 ? 1 : 0;
}

/// Runs tools/plot_tune on a tune folder; a warning if it cannot.
void plotTune(const std::string& dir) {
  const fs::path script = fs::path(TUNNELSIM_SOURCE_DIR) / "tools" / "plot_tune";
  const int status = std::system(fmt::format("'{}' '{}'", script.string(), dir).c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    throw sim::OutputError(fmt::format("{}/tune.png: cannot write the plot (tools/plot_tune said why)", dir));
  }
  if (status != 0) std::cerr << "warning: plot skipped (tools/plot_tune needs /usr/bin/python3 with python3-matplotlib)\n";
}

int cmdTune(const std::string& tune_path, const std::string& out) {
  const sim::TuneSpec spec = sim::loadTune(tune_path);
  const std::vector<sim::StoredRun> runs = sim::loadStoredRuns(spec.runs_dir);
  sim::TuneOptions options;
  options.log = [](const std::string& line) { std::cerr << line << "\n"; };
  const sim::TuneReport report = sim::tune(spec, runs, options);
  sim::createFolder(out);
  const std::string md = sim::tuneMarkdown(spec, report, runs);
  sim::writeFileAtomic((fs::path(out) / "evaluations.csv").string(), sim::evaluationsCsv(spec, report));
  sim::writeFileAtomic((fs::path(out) / "best.yaml").string(), sim::bestYaml(spec, report));
  sim::writeFileAtomic((fs::path(out) / "tune.md").string(), md);
  plotTune(out);
  fmt::print("{}\nwrote {}/{{tune.md,best.yaml,evaluations.csv,tune.png}}\n", md, out);
  return 0;
}

int cmdFit(const std::string& fit_path, const std::string& out, int jobs, const std::string& scan_key, int scan_steps) {
  const sim::FitSpec spec = sim::loadFit(fit_path);
  sim::FitOptions o;
  o.out_dir = out;
  o.jobs = workerCount(jobs);
  o.cancel = stopOnSignals();
  const auto start = std::chrono::steady_clock::now();
  o.log = [&](const std::string& line) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << fmt::format("[{:6.0f} s] {}\n", elapsed, line);
  };
  if (!scan_key.empty()) {
    size_t k = 0;
    while (k < spec.parameters.size() && spec.parameters[k].key != scan_key) ++k;
    if (k == spec.parameters.size()) throw UsageError(fmt::format("fit --scan: '{}' is not a parameter of {}", scan_key, fit_path));
    const std::vector<sim::FitPoint> points = sim::scan(spec, k, scan_steps, o);
    if (g_cancel) return 130;
    const std::string md = sim::scanMarkdown(spec, k, points);
    sim::writeFileAtomic((fs::path(out) / ("scan_" + scan_key + ".md")).string(), md);
    fmt::print("{}", md);
    return 0;
  }
  const sim::FitReport report = sim::fit(spec, o);
  if (report.cancelled) {
    std::cerr << fmt::format("interrupted: evaluated points stay in {}/points; running the fit again resumes\n", out);
    return 130;
  }
  const std::string md = sim::fitMarkdown(spec, report);
  sim::writeFileAtomic((fs::path(out) / "fit.md").string(), md);
  sim::writeFileAtomic((fs::path(out) / "best.yaml").string(), sim::fitOverridesYaml(spec, report));
  fmt::print("{}\nwrote {}/{{fit.md,best.yaml}}\n", md, out);
  return report.within_tolerance ? 0 : 1;
}

int cmdReplay(const std::string& log_path, const std::string& truth_path, const std::string& scenario_path,
              bool skip_bad_rows) {
  estimator::LogReadReport read;
  const estimator::SensorLog log = estimator::readLogFile(log_path, {skip_bad_rows}, &read);
  if (read.skipped_rows > 0) {
    std::cerr << fmt::format("skipped {} row(s) the module could not have written; the first: {}\n",
                             read.skipped_rows, read.first_skipped);
  }
  sim::EstimatorsOptions options;
  if (!scenario_path.empty()) options = sim::loadEstimators(scenario_path);
  const std::map<std::string, estimator::DistanceTrack> tracks = estimator::runEstimators(options, log);
  std::optional<estimator::ReferenceTrack> reference;
  if (!truth_path.empty()) reference = estimator::readReferenceFile(truth_path);
  fmt::print("{} readouts from {}\n", log.size(), log_path);
  for (const auto& [name, track] : tracks) {
    if (reference) {
      const estimator::Score s = estimator::score(track, *reference);
      fmt::print("  {:<31} {:8.3f} m  error {:+7.3f} m ({:+6.2f} %)  rmse {:.3f} m\n", name, s.distance_m,
                 s.error_m, s.error_pct, s.rmse_m);
    } else {
      fmt::print("  {:<31} {:8.3f} m\n", name, track.distance_m.empty() ? 0.0 : track.distance_m.back());
    }
  }
  return 0;
}

/// Prints an error; returns 2 for input the user can fix, 1 for a failure while running.
int reportError(const std::exception& e) {
  if (const auto* config = dynamic_cast<const sim::ConfigError*>(&e)) {
    for (const sim::ConfigIssue& issue : config->issues()) std::cerr << "error: " << issue.text() << "\n";
    return kBadInput;
  }
  std::cerr << "error: " << e.what() << "\n";
  const bool bad_input = dynamic_cast<const UsageError*>(&e) || dynamic_cast<const estimator::LogError*>(&e) ||
                         dynamic_cast<const render::SceneError*>(&e) || dynamic_cast<const sim::ScenarioError*>(&e);
  return bad_input ? kBadInput : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe rasterises in the calling thread: for the sensor's 64² view its worker threads'
  // hand-offs cost more than they share (a 10 m run: 5.5–6.8 s wall with them, 4.3 s without).
  // Batches use the cores by running scenarios side by side instead. The user's value wins.
  ::setenv("LP_NUM_THREADS", "0", 0);
  CLI::App app{"TunnelSim: optical-flow distance measurement in dark tunnels, simulated"};
  app.require_subcommand(1);
  std::string scenario, out, raw, tiles_png, log_path, truth_path, config_path = "configs/floor_leds.yaml";
  std::optional<uint64_t> seed;
  double time_s = 0;
  bool no_limits = false;

  CLI::App* run = app.add_subcommand("run", "Simulate one scenario, write log.csv, truth.csv, result.json");
  run->add_option("scenario", scenario, "scenario YAML")->required();
  run->add_option("--out", out, "output folder")->required();
  run->add_option("--seed", seed, "override the scenario seed");
  run->add_flag("--no-limits", no_limits, "run even if the estimate exceeds a day or 8 GB");

  CLI::App* render = app.add_subcommand("render", "Write the 64x64 frame the PX4Flow sees at a time");
  render->add_option("scenario", scenario, "scenario YAML")->required();
  render->add_option("--time", time_s, "time in seconds (default 1)");
  time_s = 1.0;
  render->add_option("--out", out, "8-bit 64x64 PNG");
  render->add_option("--raw", raw, "16-bit 256x256 radiance PNG");
  render->add_option("--tiles", tiles_png, "the frame x8 with the firmware's 25 tiles: what passed the feature check, what matched");
  std::string sheet_dir;
  render->add_option("--sheet", sheet_dir, "folder for contact_sheet.png and tiles_sheet.png: every surface x lighting preset");
  render->add_option("--seed", seed, "override the scenario seed");

  CLI::App* config = app.add_subcommand("config", "Print the resolved scenario with every default");
  config->add_option("scenario", scenario, "scenario YAML")->required();
  config->add_option("--seed", seed, "override the scenario seed");

  CLI::App* replay = app.add_subcommand("replay", "Run the estimators on a log.csv (simulated or recorded)");
  replay->add_option("log", log_path, "log.csv")->required();
  replay->add_option("--truth", truth_path, "truth.csv to score against");
  replay->add_option("--config", scenario, "scenario YAML, or a best.yaml, whose estimator options to use");
  bool skip_bad_rows = false;
  replay->add_flag("--skip-bad-rows", skip_bad_rows,
                   "drop rows with values the module cannot write (counted on stderr) instead of failing");

  CLI::App* batch = app.add_subcommand("batch", "Run a batch of scenarios (a matrix of overrides) on all cores");
  std::string batch_path, shard;
  int jobs = 0;
  bool resume = false;
  batch->add_option("batch", batch_path, "batch YAML")->required();
  batch->add_option("--out", out, "output folder (default out/<batch name>)");
  batch->add_option("--jobs", jobs, "worker threads (default: all cores)");
  batch->add_flag("--resume", resume, "skip the runs already in OUT/runs.jsonl");
  batch->add_flag("--no-limits", no_limits, "run even if the estimate exceeds a day, 8 GB a run or 100,000 runs");
  batch->add_option("--shard", shard, "run only shard K of N (K/N), for clusters");

  CLI::App* merge = app.add_subcommand("merge", "Merge the runs of shard folders and make the tables");
  std::vector<std::string> merge_dirs;
  merge->add_option("dirs", merge_dirs, "shard folders")->required();
  merge->add_option("--out", out, "merged folder")->required();

  CLI::App* check = app.add_subcommand("check", "Run a check suite: a batch and bounds on its results");
  std::string suite_path, junit;
  check->add_option("suite", suite_path, "check suite YAML")->required();
  check->add_option("--out", out, "output folder (default out/<suite name>)");
  check->add_option("--junit", junit, "write a JUnit XML report here");
  check->add_option("--jobs", jobs, "worker threads (default: all cores)");
  check->add_flag("--no-limits", no_limits, "run even if the estimate exceeds a day, 8 GB a run or 100,000 runs");
  check->add_flag("--resume", resume, "keep the runs already recorded in --out (e.g. a finished batch)");

  CLI::App* fit = app.add_subcommand("fit", "Fit a batch's parameters to its reference table; print residuals and sensitivities");
  std::string fit_path;
  fit->add_option("fit", fit_path, "fit YAML (configs/table1_fit.yaml)")->required();
  fit->add_option("--out", out, "output folder: fit.md, best.yaml, points/ (resumable)")->required();
  fit->add_option("--jobs", jobs, "worker threads (default: all cores)");
  std::string scan_key;
  int scan_steps = 3;
  fit->add_option("--scan", scan_key, "instead of fitting, sweep this parameter (others at their start)");
  fit->add_option("--scan-steps", scan_steps, "steps each side of the start (default 3)");

  CLI::App* tune = app.add_subcommand("tune", "Tune an estimator's options on a batch's stored logs (no rendering), with held-out scores");
  std::string tune_path;
  tune->add_option("tune", tune_path, "tune YAML (configs/tune_kalman.yaml)")->required();
  tune->add_option("--out", out, "output folder: tune.md, best.yaml, evaluations.csv, tune.png")->required();

  CLI::App* flight = app.add_subcommand("flight-options", "Write a scenario's or a best.yaml's estimator options as a C++ header for the flight build");
  std::string flight_path;
  flight->add_option("config", flight_path, "scenario YAML or a tune's best.yaml")->required();
  flight->add_option("--out", out, "header to write (estimator_options.hpp)")->required();

  CLI::App* scene_cmd = app.add_subcommand("scene", "Scene tools");
  CLI::App* scene_export = scene_cmd->add_subcommand("export", "Write a scene's geometry to OBJ/glTF/PLY/STL");
  std::string scene_path;
  scene_export->add_option("scene", scene_path, "scene YAML (scenes/*.yaml)")->required();
  scene_export->add_option("--out", out, "file to write; the extension picks the format")->required();
  scene_cmd->require_subcommand(1);

  CLI::App* bench = app.add_subcommand("bench", "Google Benchmark of each pipeline stage");
  bench->add_option("--config", config_path, "scenario YAML to benchmark on");
  bench->allow_extras();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }

  try {
    if (*run) return cmdRun(scenario, out, seed, no_limits);
    if (*render) {
      if (!sheet_dir.empty()) return cmdSheet(scenario, time_s, sheet_dir, seed);
      if (out.empty() && raw.empty() && tiles_png.empty()) throw UsageError("render: give --out, --raw, --tiles or --sheet");
      return cmdRender(scenario, time_s, out, raw, tiles_png, seed);
    }
    if (*config) {
      std::cout << sim::dumpScenario(load(scenario, seed));
      return 0;
    }
    if (*replay) return cmdReplay(log_path, truth_path, scenario, skip_bad_rows);
    auto defaultOut = [&](const std::string& file) {
      return out.empty() ? (fs::path("out") / fs::path(file).stem()).string() : out;
    };
    if (*batch) return cmdBatch(batch_path, defaultOut(batch_path), jobs, resume, shard, no_limits);
    if (*merge) return cmdMerge(merge_dirs, out);
    if (*check) return cmdCheck(suite_path, defaultOut(suite_path), junit, jobs, resume, no_limits);
    if (*fit) return cmdFit(fit_path, out, jobs, scan_key, scan_steps);
    if (*tune) return cmdTune(tune_path, out);
    if (*flight) {
      sim::writeFileAtomic(out, sim::flightOptionsHeader(sim::loadEstimators(flight_path), flight_path));
      fmt::print("wrote {}\n", out);
      return 0;
    }
    if (*scene_export) {
      render::exportScene(render::buildScene(sim::loadSceneOptions(scene_path)), out);
      fmt::print("wrote {}\n", out);
      return 0;
    }
    if (*bench) return tools::runBenchmarks(config_path, bench->remaining());
  } catch (const std::exception& e) {
    return reportError(e);
  }
  return 0;
}
