#include "tools/commands.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_cost.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/check.hpp"
#include "sim/experiments/design.hpp"
#include "sim/experiments/fit.hpp"
#include "sim/experiments/folder_lock.hpp"
#include "sim/experiments/report.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/experiments/tune.hpp"
#include "sim/run/contact_sheet.hpp"
#include "sim/run/run_output.hpp"
#include "tools/helper_process.hpp"

namespace tunnelsim::cli {
namespace {

namespace fs = std::filesystem;

/// A word as a POSIX shell reads it back: quoted when it holds anything but plain characters.
std::string shellWord(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                           std::string::npos) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// What a stopped command says before it exits 128 + the signal.
/// A search's progress lines on stderr, each stamped with the seconds since it began.
std::function<void(const std::string&)> progressLines() {
  const auto start = std::chrono::steady_clock::now();
  return [start](const std::string& line) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << fmt::format("[{:6.0f} s] {}\n", elapsed, line);
  };
}

int stopped(const std::string& what, const std::string& again) {
  std::cerr << fmt::format("\nstopped by {}: {}; to go on: {}\n", signalName(stopSignal()), what, again);
  return stoppedExitCode();
}

/// Warns on a skipped plot; a plot helper that failed or was killed is an error.
void plot(const std::string& helper, const std::vector<std::string>& args, const std::atomic<bool>* stop) {
  if (const std::string warning = runPlotHelper(helper, args, stop); !warning.empty()) {
    std::cerr << "warning: " << warning << "\n";
  }
}

/// The contact sheet: one sensor frame per run, labelled, in matrix order.
void writeContactSheet(const sim::BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs,
                       const std::string& dir) {
  std::vector<const nlohmann::json*> ordered;
  for (const auto& [id, j] : runs) ordered.push_back(&j);
  std::sort(ordered.begin(), ordered.end(), [](auto* a, auto* b) { return (*a)["index"] < (*b)["index"]; });
  std::vector<sim::LabelledFrame> frames;
  for (const nlohmann::json* j : ordered) {
    std::string label;
    for (const auto& [axis, value] : (*j)["labels"].items()) label += (label.empty() ? "" : " ") + value.get<std::string>();
    if (j->contains("result")) label += fmt::format(" q{:.0f}", (*j)["result"]["flow"]["mean_quality"].get<double>());
    else label += " FAILED";
    const fs::path png = fs::path(dir) / "runs" / (*j)["id"].get<std::string>() / "frame.png";
    frames.push_back({label, fs::exists(png) ? cv::imread(png.string(), cv::IMREAD_GRAYSCALE) : cv::Mat()});
  }
  if (frames.empty()) return;
  // One column per value of the table's column axis, when the batch has one.
  const sim::BatchAxis* table_columns = sim::findAxis(spec, spec.table_columns);
  const int columns = table_columns ? int(table_columns->values.size()) : 4;
  sim::writeImageAtomic((fs::path(dir) / "contact_sheet.png").string(), sim::composeFrameGrid(frames, columns));
}

/// Tables, report, contact sheet and plots of a batch folder.
void summarise(const sim::BatchSpec& spec, const std::string& dir, const std::string& run_plots,
               const std::atomic<bool>* stop) {
  const auto runs = sim::readBatchRuns(spec, dir);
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
  writeContactSheet(spec, runs, dir);
  plot("plot_batch", {dir, "--run-plots", run_plots}, stop);
}

struct BatchArgs {
  std::string batch, out, shard, run_plots = "50";
  int jobs = 0;
  bool resume = false, no_limits = false;
};

std::pair<int, int> parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || n < 1 || k < 0 || k >= n || !in.eof()) {
    throw UsageError(fmt::format("--shard {}: expected K/N with 0 <= K < N", text));
  }
  return {k, n};
}

/// The progress bar: redrawn in place on a terminal, a line every few seconds in a log.
std::function<void(const sim::BatchProgress&)> progressBar(bool terminal) {
  const auto start = std::chrono::steady_clock::now();
  return [start, terminal](const sim::BatchProgress& p) {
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
}

/// A batch into its folder, held for the whole time; the exit code (0, 1 a run failed, 128 +
/// signal when stopped).
int runBatchInto(const BatchArgs& a, const sim::BatchSpec& spec) {
  sim::BatchOptions o;
  o.out_dir = a.out;
  // Workers are processes (sim::BatchWorkers): llvmpipe renders one context at a time per
  // process, so threads would take turns.
  o.jobs = workerCount(a.jobs);
  const sim::BatchCost cost = sim::estimateBatch(spec, sim::expandBatch(spec), o.jobs);
  if (const std::string why = sim::exceedsLimits(cost, {}); !why.empty() && !a.no_limits) {
    throw UsageError(fmt::format("{}: {}", a.batch, why));
  }
  const sim::FolderLock held(a.out);
  std::cerr << fmt::format("{}: {} runs, {} (estimated), ~{:.0f} min on {} workers\n", a.batch, cost.runs,
                           sim::describe(cost.total), cost.seconds_on_jobs / 60, o.jobs);
  o.resume = a.resume;
  if (!a.shard.empty()) std::tie(o.shard, o.shards) = parseShard(a.shard);
  o.cancel = stopOnSignals();
  const bool terminal = isatty(STDERR_FILENO);
  o.progress_interval_s = terminal ? 0.5 : 5.0;
  o.progress = progressBar(terminal);
  sim::writeFileAtomic((fs::path(a.out) / "batch.json").string(),
                       nlohmann::json{{"batch_file", fs::absolute(a.batch).lexically_normal().string()}}.dump(2) + "\n");
  const sim::BatchSummary s = sim::runBatch(spec, o);
  std::cerr << "\n";
  const std::string again = fmt::format("tunnelsim batch {} --out {} --resume{}", shellWord(a.batch), shellWord(a.out),
                                        a.shard.empty() ? "" : " --shard " + a.shard);
  if (s.cancelled) return stopped(fmt::format("{} runs recorded in {}/runs.jsonl", s.done + s.skipped, a.out), again);
  summarise(spec, a.out, a.run_plots, o.cancel);
  if (stopSignal()) return stopped(fmt::format("every run is recorded in {}, its plots are not", a.out), again);
  fmt::print("{} runs ({} skipped as done), {} failed; wrote {}/{{runs.jsonl,table.md,table.csv,{}contact_sheet.png,plots/}}\n",
             s.total, s.skipped, s.failed, a.out, spec.report_algorithm_axes ? "report.md,report.csv," : "");
  return s.failed > 0 ? 1 : 0;
}

void addBatchOptions(CLI::App* cmd, BatchArgs& a) {
  cmd->add_option("--jobs", a.jobs, "worker processes (default: all cores)");
  cmd->add_flag("--no-limits", a.no_limits, "run even if the estimate exceeds a day, 8 GB a run or 100,000 runs");
  cmd->add_option("--run-plots", a.run_plots, "plot distance over time for the first N runs, or all (default 50)");
}


Subcommand addBatch(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* batch = app.add_subcommand("batch", "Run a batch of scenarios (a matrix of overrides) on all cores");
  batch->add_option("batch", a->batch, "batch YAML")->required();
  batch->add_option("--out", a->out, "output folder (default out/<batch name>)");
  batch->add_flag("--resume", a->resume, "skip the runs already in OUT/runs.jsonl");
  batch->add_option("--shard", a->shard, "run only shard K of N (K/N), for clusters");
  addBatchOptions(batch, *a);
  return {batch, [a] {
            BatchArgs args = *a;
            args.out = outOrDefault(a->out, a->batch);
            return runBatchInto(args, sim::loadBatch(args.batch));
          }};
}

Subcommand addMerge(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;
    std::string out, run_plots = "50";
  };
  auto o = std::make_shared<Options>();
  CLI::App* merge = app.add_subcommand("merge", "Merge the runs of shard folders and make the tables");
  merge->add_option("dirs", o->dirs, "shard folders")->required();
  merge->add_option("--out", o->out, "merged folder")->required();
  merge->add_option("--run-plots", o->run_plots, "plot distance over time for the first N runs, or all (default 50)");
  return {merge, [o] {
            std::map<std::string, nlohmann::json> all;
            std::string batch_file;
            for (const std::string& dir : o->dirs) {
              if (!fs::exists(fs::path(dir) / "runs.jsonl")) throw UsageError(fmt::format("{}: no runs.jsonl", dir));
            }
            const sim::FolderLock held(o->out);
            for (const std::string& dir : o->dirs) {
              std::ifstream meta(fs::path(dir) / "batch.json");
              if (meta && batch_file.empty()) batch_file = nlohmann::json::parse(meta).value("batch_file", "");
              for (const auto& [id, j] : sim::readRuns(dir)) {
                all[id] = j;
                const fs::path from = fs::path(dir) / "runs" / id, to = fs::path(o->out) / "runs" / id;
                if (fs::exists(from) && fs::absolute(from) != fs::absolute(to)) {
                  fs::create_directories(to.parent_path());
                  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
                }
              }
            }
            sim::writeRuns(o->out, all);
            fmt::print("merged {} runs from {} folders into {}/runs.jsonl\n", all.size(), o->dirs.size(), o->out);
            if (!batch_file.empty()) {
              sim::writeFileAtomic((fs::path(o->out) / "batch.json").string(),
                                   nlohmann::json{{"batch_file", batch_file}}.dump(2) + "\n");
              summarise(sim::loadBatch(batch_file), o->out, o->run_plots, stopOnSignals());
            }
            return stopSignal() ? stoppedExitCode() : 0;
          }};
}

Subcommand addCheck(CLI::App& app) {
  struct Options : BatchArgs {
    std::string suite, junit;
  };
  auto o = std::make_shared<Options>();
  CLI::App* check = app.add_subcommand("check", "Run a check suite: a batch and bounds on its results");
  check->add_option("suite", o->suite, "check suite YAML")->required();
  check->add_option("--out", o->out, "output folder (default out/<suite name>)");
  check->add_option("--junit", o->junit, "write a JUnit XML report here");
  check->add_flag("--resume", o->resume, "keep the runs already recorded in --out (e.g. a finished batch)");
  addBatchOptions(check, *o);
  return {check, [o] {
            const sim::CheckSuite suite = sim::loadCheckSuite(o->suite);
            BatchArgs args = *o;
            args.batch = suite.batch.file;
            args.out = outOrDefault(o->out, o->suite);
            const int code = runBatchInto(args, suite.batch);
            if (stopSignal()) return code;
            const auto outcomes = sim::evaluateChecks(suite, sim::readBatchRuns(suite.batch, args.out));
            int failures = 0;
            for (const sim::CheckOutcome& c : outcomes) {
              fmt::print("{} {}: {}\n", c.passed ? "PASS" : "FAIL", c.name, c.message);
              failures += !c.passed;
            }
            if (!o->junit.empty()) sim::writeFileAtomic(o->junit, sim::junitXml(suite, outcomes));
            fmt::print("{} passed, {} failed\n", outcomes.size() - failures, failures);
            return failures > 0 || code != 0 ? 1 : 0;
          }};
}

Subcommand addFit(CLI::App& app) {
  struct Options {
    std::string fit, out, scan_key;
    int jobs = 0, scan_steps = 3;
    bool cross_validate = false;
    double start_offset = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* fit = app.add_subcommand("fit", "Fit a batch's parameters to its reference table; print residuals and sensitivities");
  fit->add_option("fit", o->fit, "fit YAML (configs/table1_fit.yaml)")->required();
  fit->add_option("--out", o->out, "output folder: fit.md, best.yaml, points/ (resumable)")->required();
  fit->add_option("--jobs", o->jobs, "worker processes (default: all cores)");
  fit->add_option("--scan", o->scan_key, "instead of fitting, sweep this parameter (others at their start)");
  fit->add_option("--scan-steps", o->scan_steps, "steps each side of the start (default 3)");
  fit->add_flag("--cross-validate", o->cross_validate,
                "after the fit, hold each reference cell out in turn, re-fit on the others and predict it: "
                "cross_validation.md with the held-out residuals and their RMS");
  fit->add_option("--start-offset", o->start_offset,
                  "start the fit (and each fold) this many steps from the file's start: + for the first parameter, "
                  "- for the second, ... (default 0)");
  return {fit, [o] {
            const sim::FitSpec spec = sim::loadFit(o->fit);
            size_t scanned = spec.parameters.size();
            if (!o->scan_key.empty()) {
              scanned = 0;
              while (scanned < spec.parameters.size() && spec.parameters[scanned].key != o->scan_key) ++scanned;
              if (scanned == spec.parameters.size()) {
                throw UsageError(fmt::format("fit --scan: '{}' is not a parameter of {}", o->scan_key, o->fit));
              }
            }
            const sim::FolderLock held(o->out);
            sim::FitOptions f;
            f.out_dir = o->out;
            f.jobs = workerCount(o->jobs);
            f.cancel = stopOnSignals();
            f.start_offset_steps = o->start_offset;
            f.log = progressLines();
            const std::string again = fmt::format("the same command: its evaluated points stay in {}/points", o->out);
            if (!o->scan_key.empty()) {
              const std::vector<sim::FitPoint> points = sim::scan(spec, scanned, o->scan_steps, f);
              if (stopSignal()) return stopped("the scan is incomplete", again);
              const std::string md = sim::scanMarkdown(spec, scanned, points);
              sim::writeFileAtomic((fs::path(o->out) / ("scan_" + o->scan_key + ".md")).string(), md);
              fmt::print("{}", md);
              return 0;
            }
            const sim::FitReport report = sim::fit(spec, f);
            if (report.cancelled) return stopped("the fit is incomplete", again);
            const std::string md = sim::fitMarkdown(spec, report);
            sim::writeFileAtomic((fs::path(o->out) / "fit.md").string(), md);
            sim::writeFileAtomic((fs::path(o->out) / "best.yaml").string(), sim::fitOverridesYaml(spec, report));
            fmt::print("{}\nwrote {}/{{fit.md,best.yaml}}\n", md, o->out);
            if (o->cross_validate) {
              const sim::CrossValidation cv = sim::crossValidate(spec, f);
              if (cv.cancelled) return stopped("the cross-validation is incomplete", again);
              const std::string cv_md = sim::crossValidationMarkdown(spec, cv, report.best, o->start_offset);
              sim::writeFileAtomic((fs::path(o->out) / "cross_validation.md").string(), cv_md);
              fmt::print("{}\nwrote {}/cross_validation.md\n", cv_md, o->out);
            }
            return report.within_tolerance ? 0 : 1;
          }};
}

Subcommand addTune(CLI::App& app) {
  struct Options {
    std::string tune, out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* tune = app.add_subcommand(
      "tune", "Tune an estimator's options on a batch's stored logs (no rendering), with held-out scores");
  tune->add_option("tune", o->tune, "tune YAML (configs/tune_kalman.yaml)")->required();
  tune->add_option("--out", o->out, "output folder: tune.md, best.yaml, evaluations.csv, tune.png")->required();
  return {tune, [o] {
            const sim::TuneSpec spec = sim::loadTune(o->tune);
            const std::vector<sim::StoredRun> runs = sim::loadTuneRuns(spec);
            const sim::FolderLock held(o->out);
            sim::TuneOptions options;
            options.log = [](const std::string& line) { std::cerr << line << "\n"; };
            const sim::TuneReport report = sim::tune(spec, runs, options);
            const std::string md = sim::tuneMarkdown(spec, report, runs);
            sim::writeFileAtomic((fs::path(o->out) / "evaluations.csv").string(), sim::evaluationsCsv(spec, report));
            sim::writeFileAtomic((fs::path(o->out) / "best.yaml").string(), sim::bestYaml(spec, report));
            sim::writeFileAtomic((fs::path(o->out) / "tune.md").string(), md);
            plot("plot_tune", {o->out}, stopOnSignals());
            fmt::print("{}\nwrote {}/{{tune.md,best.yaml,evaluations.csv,tune.png}}\n", md, o->out);
            return stopSignal() ? stoppedExitCode() : 0;
          }};
}

}  // namespace

Subcommand addDesign(CLI::App& app) {
  struct Options {
    std::string design, out, shard;
    std::vector<std::string> imports;
    int jobs = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* design = app.add_subcommand("design", "Search the module designs and algorithms of a design file over its conditions and unknowns");
  design->add_option("design", o->design, "design YAML (configs/design_dtss.yaml)")->required();
  design->add_option("--out", o->out, "output folder: design.md, best.yaml, designs.csv, contact_sheet.png, pareto.png, evaluations/ (resumable)")->required();
  design->add_option("--jobs", o->jobs, "worker processes (default: all cores)");
  design->add_option("--shard", o->shard, "screen only shard K of N (K/N) of the choices' combinations, confirm nothing (clusters)");
  design->add_option("--import", o->imports, "shard folders whose evaluations are taken in first (the search then skips them)");
  return {design, [o] {
            const sim::DesignSpec spec = sim::loadDesign(o->design);
            const sim::FolderLock held(o->out);
            sim::DesignOptions d;
            d.out_dir = o->out;
            d.jobs = workerCount(o->jobs);
            d.cancel = stopOnSignals();
            d.log = progressLines();
            if (!o->shard.empty()) std::tie(d.shard, d.shards) = parseShard(o->shard);
            if (!o->imports.empty()) {
              fmt::print("imported {} evaluations\n", sim::importEvaluations(o->imports, o->out));
            }
            const sim::DesignReport report = sim::searchDesigns(spec, d);
            const std::string again = fmt::format("the same command: its evaluations stay in {}/evaluations", o->out);
            if (report.cancelled) return stopped("the search is incomplete", again);
            if (report.sharded) {
              fmt::print("screened {} designs of shard {} ({} runs); the whole search takes them in with --import {}\n",
                         report.results.size(), o->shard, report.runs, o->out);
              return 0;
            }
            const std::string md = sim::designMarkdown(spec, report);
            sim::writeFileAtomic((fs::path(o->out) / "design.md").string(), md);
            sim::writeFileAtomic((fs::path(o->out) / "best.yaml").string(), sim::designBestYaml(spec, report));
            sim::writeFileAtomic((fs::path(o->out) / "designs.csv").string(), sim::designCsv(spec, report));
            if (report.best >= 0) {  // what the recommendation sees, 1 s into its flight (as render --sheet)
              const std::vector<sim::SheetCell> cells = sim::sheetCells(sim::recommendedConfig(spec, report), 1.0);
              sim::writeImageAtomic((fs::path(o->out) / "contact_sheet.png").string(), sim::composeSheet(cells));
            }
            plot("plot_design", {o->out}, stopOnSignals());
            fmt::print("{}\nwrote {}/{{design.md,best.yaml,designs.csv,contact_sheet.png,pareto.png}}\n", md, o->out);
            return 0;
          }};
}

std::vector<Subcommand> addExperimentCommands(CLI::App& app) {
  return {addBatch(app), addMerge(app), addCheck(app), addFit(app), addTune(app), addDesign(app)};
}

}  // namespace tunnelsim::cli
