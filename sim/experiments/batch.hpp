#pragma once
// Running a batch (sim/experiments/batch_spec.hpp): its runs on worker processes or threads,
// the longest first, each recorded in runs.jsonl as it ends; resumable and shardable.

#include <atomic>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/experiments/batch_spec.hpp"

namespace tunnelsim::sim {

/// Where a batch stands: runs, and camera frames over all workers (the total is the runs'
/// nominal frame counts, corrected to the real count as each run ends).
struct BatchProgress {
  size_t runs_done = 0, runs_total = 0, failed = 0;
  int64_t frames_done = 0, frames_total = 0;
};

/// How jobs > 1 run side by side.
enum class BatchWorkers {
  Processes,  ///< forked worker processes (default: llvmpipe renders one context at a time per
              ///< process); threads instead when this process has used GL already
  Threads,    ///< threads of this process, one GL context each
};

struct BatchOptions {
  std::string out_dir;
  int jobs = 1;                      ///< workers
  BatchWorkers workers = BatchWorkers::Processes;  ///< what a worker is, when jobs > 1
  bool resume = false;               ///< skip runs already in runs.jsonl
  int shard = 0, shards = 1;         ///< run only indices ≡ shard (mod shards)
  bool write_runs = true;            ///< per-run folders (log.csv, ..., frame.png)
  const std::atomic<bool>* cancel = nullptr;  ///< set to stop early (runs under way are dropped)
  /// Called every progress_interval_s while runs go on, and once at the end; from the calling thread.
  std::function<void(const BatchProgress&)> progress;
  double progress_interval_s = 0.5;
};

struct BatchSummary {
  size_t total = 0, done = 0, failed = 0, skipped = 0;
  bool cancelled = false;
};

/// Runs the batch, appending to out_dir/runs.jsonl, then rewrites it in matrix order.
BatchSummary runBatch(const BatchSpec& spec, const BatchOptions& options);

/// The records of `dir` that are runs of `spec` as it is now: a folder resumed after its batch
/// file changed also holds runs of the earlier file (kept, never tabled with these).
std::map<std::string, nlohmann::json> readBatchRuns(const BatchSpec& spec, const std::string& dir);

/// One point of a search (a fit's parameter values, a design): its batch run into `dir`,
/// resumed, without per-run folders; its records (readBatchRuns) read back. Adds the runs it made to
/// `runs_made`; throws ScenarioCancelled when `cancel` stops it.
std::map<std::string, nlohmann::json> runSearchPoint(const BatchSpec& spec, const std::string& dir, int jobs,
                                                     const std::atomic<bool>* cancel, size_t& runs_made);

}  // namespace tunnelsim::sim
