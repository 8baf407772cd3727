#include "sim/experiments/batch.hpp"
#include "sim/experiments/batch_tables.hpp"
#include "sim/experiments/run_records.hpp"

#include <fmt/format.h>
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <thread>

#include "render/gl_workspace.hpp"
#include "sim/experiments/run_queue.hpp"
#include "sim/experiments/run_records.hpp"
#include "sim/experiments/worker_pool.hpp"
#include "sim/run/run_output.hpp"
#include "sim/run/scenario.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

/// Counters the workers share: in memory mapped shared, so that forked worker processes share
/// them too (lock-free atomics work across processes).
struct Tally {
  std::atomic<size_t> done{0}, failed{0};
  std::atomic<int64_t> frames_done{0}, frames_total{0};
  std::atomic<bool> stopped{false};  ///< an output error: no worker starts another run
  char stop_reason[1024] = {};       ///< the first such error, written once by whoever set stopped
  void stop(const char* reason) {
    bool expected = false;
    if (stopped.compare_exchange_strong(expected, true)) std::strncpy(stop_reason, reason, sizeof(stop_reason) - 1);
  }
};
static_assert(std::atomic<size_t>::is_always_lock_free && std::atomic<int64_t>::is_always_lock_free);

/// A Tally in an anonymous shared mapping, unmapped when it goes.
class SharedTally {
 public:
  SharedTally() {
    void* p = ::mmap(nullptr, sizeof(Tally), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::runtime_error("runBatch(): cannot map the workers' shared counters");
    tally_ = new (p) Tally;
  }
  ~SharedTally() { ::munmap(tally_, sizeof(Tally)); }
  SharedTally(const SharedTally&) = delete;
  SharedTally& operator=(const SharedTally&) = delete;
  Tally& operator*() { return *tally_; }

 private:
  Tally* tally_;
};


/// Each run's group for the RunQueue (runs whose overrides differ in the seed alone), by index.
std::vector<size_t> costGroups(const std::vector<BatchRun>& runs) {
  std::map<std::string, size_t> groups;
  std::vector<size_t> group_of;
  for (const BatchRun& run : runs) {
    std::string key;
    for (const auto& [path, value] : run.overrides)
      if (path != "seed") key += path + "=" + yamlText(value) + ";";
    group_of.push_back(groups.emplace(key, groups.size()).first->second);
  }
  return group_of;
}

/// The queue of the runs to do, knowing what the recorded runs of their groups took.
RunQueue runQueue(const std::vector<BatchRun>& all, const std::vector<const BatchRun*>& todo,
                  const std::map<std::string, nlohmann::json>& recorded) {
  const std::vector<size_t> group_of = costGroups(all);
  std::vector<int64_t> known(all.empty() ? 0 : *std::max_element(group_of.begin(), group_of.end()) + 1, 0);
  for (const BatchRun& run : all) {
    const auto r = recorded.find(run.id);
    if (r != recorded.end() && r->second.value("status", "") == "ok")
      known[group_of[run.index]] = r->second["result"].value("frames", int64_t(0));
  }
  std::vector<size_t> todo_groups;
  for (const BatchRun* run : todo) todo_groups.push_back(group_of[run->index]);
  return RunQueue(todo_groups, known);
}

/// A run's camera frames at the nominal rate (0 for a run whose config does not load: it
/// will be recorded as failed, having run no frame).
int64_t nominalFrames(const BatchSpec& spec, const BatchRun& run) {
  try {
    return Scenario::nominalFrames(loadRunConfig(spec, run));
  } catch (const std::exception&) {
    return 0;
  }
}

/// Runs one scenario of the batch; returns its runs.jsonl record.
/// Draws with the worker's `workspaces`: their contexts and compiled shaders serve run after run.
nlohmann::json runOne(const BatchSpec& spec, const BatchRun& run, const BatchOptions& o, Tally& tally,
                      render::GlWorkspaces& workspaces) {
  nlohmann::json record;
  record["index"] = run.index;
  record["id"] = run.id;
  record["labels"] = run.labels;
  for (const auto& [key, value] : run.overrides) record["overrides"][key] = yamlText(value);
  try {
    const ScenarioConfig config = loadRunConfig(spec, run);
    record["seed"] = config.seed;
    Scenario scenario(config, workspaces);
    const int64_t nominal = scenario.nominalFrames();
    const RunResult result = scenario.run(o.cancel, &tally.frames_done);
    tally.frames_total += result.times.frames - nominal;  // the real count, now that it is known
    record["result"] = resultJson(config, result);
    if (o.write_runs) {
      const cv::Mat frame = scenario.view(0.5 * scenario.duration_s()).frame;
      writeRunOutputs((fs::path(o.out_dir) / "runs" / run.id).string(), config, result, {.frame = frame, .ulog_truth = {}});
    }
    record["status"] = "ok";
  } catch (const ScenarioCancelled&) {
    throw;
  } catch (const OutputError&) {
    throw;  // the output folder's fault, not the run's: the batch stops, the run stays to do
  } catch (const std::exception& e) {
    record["status"] = "failed";
    record["error"] = e.what();
  }
  return record;
}

}  // namespace

BatchSummary runBatch(const BatchSpec& spec, const BatchOptions& o) {
  std::vector<BatchRun> all = expandBatch(spec);
  BatchSummary summary;
  std::map<std::string, nlohmann::json> existing;
  if (o.resume) {
    existing = readRuns(o.out_dir);
    writeRuns(o.out_dir, existing);  // drops a torn last line before we append
  } else {
    fs::remove(fs::path(o.out_dir) / "runs.jsonl");
  }
  std::vector<const BatchRun*> todo;
  for (const BatchRun& run : all) {
    if (int(run.index % o.shards) != o.shard) continue;
    ++summary.total;
    if (existing.count(run.id)) {
      ++summary.skipped;
      continue;
    }
    todo.push_back(&run);
  }
  RunsLog log(o.out_dir);
  SharedTally shared;
  Tally& tally = *shared;
  for (const BatchRun* run : todo) tally.frames_total += nominalFrames(spec, *run);
  RunQueue queue = runQueue(all, todo, existing);  // the longest runs first, as far as known: run_queue.hpp
  auto worker = [&] {
    std::optional<render::GlWorkspaces> workspaces;  // this worker's: made with its first run
    for (std::optional<size_t> i; !tally.stopped && (i = queue.next());) {
      if (o.cancel && o.cancel->load()) return;
      try {
        if (!workspaces) workspaces.emplace();
        const nlohmann::json record = runOne(spec, *todo[*i], o, tally, *workspaces);
        log.append(record);
        const bool ok = record["status"] == "ok";
        queue.finished(*i, ok ? record["result"]["frames"].get<int64_t>() : 0);
        if (!ok) ++tally.failed;
        ++tally.done;
      } catch (const ScenarioCancelled&) {
        return;
      } catch (const std::exception& e) {  // the output folder failed us: stop, keep what is recorded
        tally.stop(e.what());
        return;
      }
    }
  };
  auto report = [&] {
    if (o.progress) {
      o.progress({tally.done + summary.skipped, summary.total, tally.failed, tally.frames_done.load(),
                  std::max(tally.frames_total.load(), tally.frames_done.load())});
    }
  };
  const int workers = int(std::clamp<size_t>(size_t(std::max(o.jobs, 1)), 1, std::max<size_t>(todo.size(), 1)));
  // A process that has used GL already cannot fork workers that use it: threads then.
  const bool processes =
      workers > 1 && o.workers == BatchWorkers::Processes && !render::glContextMadeInThisProcess();
  WorkerPool pool(workers, processes, worker);
  // While the workers run, the frames they have done (the bar moves within runs).
  auto last_report = std::chrono::steady_clock::now();
  bool forwarded = false;
  while (pool.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (o.cancel && o.cancel->load() && !forwarded) {
      pool.cancel();
      forwarded = true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= o.progress_interval_s) {
      last_report = now;
      report();
    }
  }
  const std::string died = pool.join();
  tally.frames_total = tally.frames_done.load();  // failed and cancelled runs did fewer frames than planned
  report();
  summary.done = tally.done;
  summary.failed = tally.failed;
  if (tally.stopped) {
    throw OutputError(fmt::format("{}; the {} runs recorded in {}/runs.jsonl are kept, --resume goes on",
                                  tally.stop_reason, readRuns(o.out_dir).size(), o.out_dir));
  }
  if (!died.empty() && !(o.cancel && o.cancel->load())) {
    throw std::runtime_error(fmt::format("{}: {}; the runs it had under way are not recorded (--resume goes on)",
                                         o.out_dir, died));
  }
  summary.cancelled = o.cancel && o.cancel->load();
  if (!summary.cancelled) writeRuns(o.out_dir, readRuns(o.out_dir));
  for (const auto& [id, j] : existing)
    if (j.value("status", "") != "ok") ++summary.failed;
  return summary;
}

std::map<std::string, nlohmann::json> readBatchRuns(const BatchSpec& spec, const std::string& dir) {
  std::map<std::string, nlohmann::json> runs = readRuns(dir);
  std::set<std::string> ids;
  for (const BatchRun& run : expandBatch(spec)) ids.insert(run.id);
  std::erase_if(runs, [&](const auto& kv) { return !ids.count(kv.first); });
  return runs;
}

std::map<std::string, nlohmann::json> runSearchPoint(const BatchSpec& spec, const std::string& dir, int jobs,
                                                     const std::atomic<bool>* cancel, size_t& runs_made) {
  BatchOptions o;
  o.out_dir = dir;
  o.jobs = jobs;
  o.resume = true;
  o.write_runs = false;
  o.cancel = cancel;
  const BatchSummary summary = runBatch(spec, o);
  runs_made += summary.done;
  if (summary.cancelled) throw ScenarioCancelled();
  return readBatchRuns(spec, dir);
}

}  // namespace tunnelsim::sim
