#include "sim/harness/batch.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <functional>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "render/gl_context.hpp"
#include "sim/harness/config.hpp"
#include "sim/random.hpp"
#include "sim/harness/run_output.hpp"
#include "sim/harness/run_queue.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

namespace {

std::string scalarText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::vector<std::pair<std::string, YAML::Node>> overrideList(const YAML::Node& map, const std::string& key,
                                                             IssueList& p) {
  std::vector<std::pair<std::string, YAML::Node>> out;
  if (!map) return out;
  if (!map.IsMap()) {
    p.add(map, key, "expected a map of key paths to values");
    return out;
  }
  for (const auto& kv : map) out.emplace_back(kv.first.as<std::string>(), kv.second);
  return out;
}

BatchAxis parseAxis(const YAML::Node& n, size_t i, IssueList& p) {
  BatchAxis axis;
  const std::string where = fmt::format("matrix[{}]", i);
  if (!n.IsMap() || !n["key"] || !n["values"]) {
    p.add(n, where, "expected {key: a.key.path (or a list of them), values: [...] or {label: value}, name: optional}");
    return axis;
  }
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (k != "key" && k != "values" && k != "name") p.add(kv.first, where + "." + k, "unknown key (expected key, values, name)");
  }
  const YAML::Node key = n["key"];
  if (key.IsSequence()) {
    for (const YAML::Node& k : key) axis.keys.push_back(k.as<std::string>());
  } else {
    axis.keys.push_back(key.as<std::string>());
  }
  std::string joined;
  for (const std::string& k : axis.keys) joined += (joined.empty() ? "" : "+") + k;
  axis.name = n["name"] ? n["name"].as<std::string>() : joined;
  const YAML::Node values = n["values"];
  if (values.IsSequence()) {
    for (const YAML::Node& v : values) {
      axis.labels.push_back(v.IsScalar() ? v.Scalar() : fmt::format("v{}", axis.values.size()));
      axis.values.push_back(v);
    }
  } else if (values.IsMap()) {
    for (const auto& kv : values) {
      axis.labels.push_back(kv.first.as<std::string>());
      axis.values.push_back(kv.second);
    }
  }
  if (axis.values.empty()) p.add(values, where + ".values", "expected a non-empty list or map of values");
  if (axis.keys.size() > 1) {
    for (size_t v = 0; v < axis.values.size(); ++v) {
      if (!axis.values[v].IsSequence() || axis.values[v].size() != axis.keys.size()) {
        p.add(axis.values[v], fmt::format("{}.values.{}", where, axis.labels[v]),
              fmt::format("expected a list of {} values, one per key", axis.keys.size()));
      }
    }
  }
  return axis;
}

/// A dotted key path's keys.
std::vector<std::string> keyParts(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  return parts;
}

/// Sets a dotted key path in a YAML tree, making maps on the way. A scenario's `scene: file`
/// becomes `scene: {file: ...}` so that scene keys can be overridden.
void setPath(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::vector<std::string> parts = keyParts(path);
  if (parts.size() > 1 && parts[0] == "scene" && root["scene"] && root["scene"].IsScalar()) {
    YAML::Node scene(YAML::NodeType::Map);
    scene["file"] = root["scene"].Scalar();
    root["scene"] = scene;
  }
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = YAML::Clone(value);
}

uint64_t fnv1a(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string slug(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  return out;
}

}  // namespace

static BatchSpec loadBatchUnchecked(const std::string& path) {
  IssueList p{path, {}};
  const YAML::Node root = loadYamlFile(path, "batch file");
  BatchSpec spec;
  spec.file = path;
  if (!root.IsMap()) throw ConfigError({{path, 1, "", "expected a map of batch keys"}});
  p.unknownKeys(root, {"base", "matrix", "variants", "overrides", "table", "reference", "report"}, "");
  const fs::path dir = fs::path(path).parent_path();
  if (!root["base"] || !root["base"].IsScalar()) {
    p.add(root, "base", "missing: name the base scenario (base: scenario.yaml)");
  } else {
    spec.base_file = (dir / root["base"].as<std::string>()).lexically_normal().string();
    try {
      spec.base = loadYamlFile(spec.base_file, "base scenario");
    } catch (const ConfigError&) {
      p.add(root["base"], "base", fmt::format("cannot read base scenario '{}'", spec.base_file));
    }
  }
  const YAML::Node matrix = root["matrix"];
  if (matrix && !matrix.IsSequence()) p.add(matrix, "matrix", "expected a list of axes");
  if (matrix && matrix.IsSequence()) {
    for (size_t i = 0; i < matrix.size(); ++i) spec.axes.push_back(parseAxis(matrix[i], i, p));
  }
  const std::vector<std::pair<std::string, YAML::Node>> common = overrideList(root["overrides"], "overrides", p);
  if (const YAML::Node variants = root["variants"]) {
    if (!variants.IsMap()) p.add(variants, "variants", "expected a map of named override sets");
    else
      for (const auto& kv : variants) {
        BatchVariant v{kv.first.as<std::string>(), overrideList(kv.second, "variants." + kv.first.as<std::string>(), p)};
        spec.variants.push_back(v);
      }
  }
  if (spec.variants.empty()) spec.variants.push_back({"", {}});
  for (BatchVariant& v : spec.variants) v.overrides.insert(v.overrides.begin(), common.begin(), common.end());
  std::set<std::string> names;
  for (const BatchAxis& a : spec.axes) names.insert(a.name);
  if (const YAML::Node table = root["table"]) {
    spec.table_rows = table["rows"] ? table["rows"].as<std::string>() : "";
    spec.table_columns = table["columns"] ? table["columns"].as<std::string>() : "";
    if (table["value"]) spec.table_value = table["value"].as<std::string>();
    if (spec.table_value != "distance_m" && spec.table_value != "error_m") {
      p.add(table["value"], "table.value", fmt::format("expected distance_m or error_m, got '{}'", spec.table_value));
    }
    for (const std::string& axis : {spec.table_rows, spec.table_columns}) {
      if (!names.count(axis)) p.add(table, "table", fmt::format("'{}' is not the name of a matrix axis", axis));
    }
  }
  if (const YAML::Node report = root["report"]) {
    std::vector<std::string> axes;
    if (report.IsMap()) p.unknownKeys(report, {"algorithm"}, "report");
    const YAML::Node algorithm = report.IsMap() ? report["algorithm"] : YAML::Node();
    if (algorithm && algorithm.IsSequence()) {
      for (const YAML::Node& a : algorithm) {
        axes.push_back(a.as<std::string>());
        if (!names.count(axes.back())) p.add(a, "report.algorithm", fmt::format("'{}' is not the name of a matrix axis", axes.back()));
      }
    } else if (!report.IsMap() || (algorithm && !algorithm.IsNull())) {
      p.add(report, "report", "expected {algorithm: [matrix axis names]}");
    }
    spec.report_algorithm_axes = axes;
  }
  if (const YAML::Node ref = root["reference"]) {
    BatchReference r;
    r.file = ref["file"] ? (dir / ref["file"].as<std::string>()).lexically_normal().string() : "";
    if (ref["estimator"]) r.estimator = ref["estimator"].as<std::string>();
    try {
      const YAML::Node file = loadYamlFile(r.file, "reference file");
      if (file["ground_truth_m"]) r.ground_truth_m = file["ground_truth_m"].as<double>();
      const YAML::Node cells = file["cells"];
      for (const auto& row : cells)
        for (const auto& col : row.second) r.cells[row.first.as<std::string>()][col.first.as<std::string>()] = col.second.as<double>();
      spec.reference = r;
    } catch (const YAML::Exception& e) {
      p.add(ref, "reference", fmt::format("cannot read reference cells from '{}': {}", r.file, e.what()));
    } catch (const ConfigError& e) {
      p.add(ref, "reference", fmt::format("cannot read reference cells from '{}': {}", r.file, e.issues().front().message));
    }
  }
  if (!p.issues.empty()) throw ConfigError(p.issues);
  return spec;
}

std::vector<BatchRun> expandBatch(const BatchSpec& spec) {
  std::vector<BatchRun> runs;
  size_t combos = 1;
  for (const BatchAxis& a : spec.axes) combos *= a.values.size();
  for (const BatchVariant& variant : spec.variants) {
    for (size_t c = 0; c < combos; ++c) {
      BatchRun run;
      run.index = runs.size();
      run.overrides = variant.overrides;
      std::vector<std::string> parts;
      if (!variant.name.empty()) {
        run.labels["variant"] = variant.name;
        parts.push_back(variant.name);
      }
      size_t rest = c;
      std::vector<size_t> pick(spec.axes.size());
      for (size_t a = spec.axes.size(); a-- > 0;) {  // the last axis varies fastest
        pick[a] = rest % spec.axes[a].values.size();
        rest /= spec.axes[a].values.size();
      }
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        const BatchAxis& axis = spec.axes[a];
        run.labels[axis.name] = axis.labels[pick[a]];
        const YAML::Node& value = axis.values[pick[a]];
        if (axis.keys.size() == 1) {
          run.overrides.emplace_back(axis.keys[0], value);
        } else {
          for (size_t k = 0; k < axis.keys.size(); ++k) run.overrides.emplace_back(axis.keys[k], value[k]);
        }
        parts.push_back(slug(axis.labels[pick[a]]));
      }
      // The id hashes only this run's own overrides, so editing other runs leaves it alone.
      std::vector<std::string> canonical;
      for (const auto& [key, value] : run.overrides) canonical.push_back(key + "=" + scalarText(value));
      std::sort(canonical.begin(), canonical.end());
      std::string joined;
      for (const std::string& s : canonical) joined += s + ";";
      std::string readable;
      for (const std::string& s : parts) readable += (readable.empty() ? "" : "-") + s;
      run.id = fmt::format("{}{}{:08x}", readable, readable.empty() ? "" : "-", fnv1a(joined) & 0xffffffffu);
      runs.push_back(run);
    }
  }
  return runs;
}

std::string runScenarioText(const BatchSpec& spec, const BatchRun& run) {
  YAML::Node root = YAML::Clone(spec.base);
  for (const auto& [key, value] : run.overrides) setPath(root, key, value);
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

namespace {

/// The node at a dotted key path under `node`, or an invalid one; creates nothing.
YAML::Node nodeAtPath(const YAML::Node& node, const std::string& path) {
  YAML::Node at = node;  // shares it; reset() rebinds, and reads through a const node create nothing
  for (const std::string& part : keyParts(path)) {
    const YAML::Node& here = at;
    if (!here.IsMap() || !here[part]) return YAML::Node(YAML::NodeType::Undefined);
    at.reset(here[part]);
  }
  return at;
}

/// A run's scenario is generated text whose lines are nobody's, so an issue found in it is put
/// where its value came from: the batch file at the override that set it (the last that covers
/// the key, as in the scenario), else the base scenario at its own line.
ConfigIssue atOrigin(const BatchSpec& spec, const BatchRun& run, ConfigIssue issue) {
  std::string file;
  YAML::Mark mark = YAML::Mark::null_mark();
  for (const auto& [key, value] : run.overrides) {
    if (issue.key != key && issue.key.rfind(key + ".", 0) != 0) continue;
    const YAML::Node inside = issue.key == key ? value : nodeAtPath(value, issue.key.substr(key.size() + 1));
    file = spec.file;
    mark = (inside.IsDefined() ? inside : value).Mark();
  }
  if (const YAML::Node in_base = nodeAtPath(spec.base, issue.key);
      file.empty() && !issue.key.empty() && in_base.IsDefined()) {
    file = spec.base_file;
    mark = in_base.Mark();
  }
  if (!file.empty()) issue.file = fmt::format("{} (run {})", file, run.id);
  issue.line = mark.is_null() ? 0 : mark.line + 1;
  return issue;
}

}  // namespace

ScenarioConfig loadRunConfig(const BatchSpec& spec, const BatchRun& run) {
  const std::string source = fmt::format("{} (run {})", spec.file, run.id);
  try {
    return loadScenarioText(runScenarioText(spec, run), source, fs::path(spec.base_file).parent_path().string());
  } catch (const ConfigError& e) {
    std::vector<ConfigIssue> issues;
    for (const ConfigIssue& issue : e.issues()) issues.push_back(issue.file == source ? atOrigin(spec, run, issue) : issue);
    throw ConfigError(issues);
  }
}

std::map<std::string, nlohmann::json> readRuns(const std::string& dir) {
  std::map<std::string, nlohmann::json> runs;
  std::ifstream in(fs::path(dir) / "runs.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      runs[j.at("id").get<std::string>()] = j;
    } catch (const nlohmann::json::exception&) {
      // a line torn by a kill mid-write: that run did not finish
    }
  }
  return runs;
}

void writeRuns(const std::string& dir, const std::map<std::string, nlohmann::json>& runs) {
  std::vector<const nlohmann::json*> ordered;
  for (const auto& [id, j] : runs) ordered.push_back(&j);
  std::sort(ordered.begin(), ordered.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
    return std::make_pair(a->value("index", size_t(0)), a->value("id", std::string())) <
           std::make_pair(b->value("index", size_t(0)), b->value("id", std::string()));
  });
  std::string text;
  for (const nlohmann::json* j : ordered) text += j->dump() + "\n";
  createFolder(dir);
  writeFileAtomic((fs::path(dir) / "runs.jsonl").string(), text);
}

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
      if (path != "seed") key += path + "=" + scalarText(value) + ";";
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
nlohmann::json runOne(const BatchSpec& spec, const BatchRun& run, const BatchOptions& o, Tally& tally) {
  nlohmann::json record;
  record["index"] = run.index;
  record["id"] = run.id;
  record["labels"] = run.labels;
  for (const auto& [key, value] : run.overrides) record["overrides"][key] = scalarText(value);
  try {
    const ScenarioConfig config = loadRunConfig(spec, run);
    record["seed"] = config.seed;
    Scenario scenario(config);
    const int64_t nominal = scenario.nominalFrames();
    const RunResult result = scenario.run(o.cancel, &tally.frames_done);
    tally.frames_total += result.times.frames - nominal;  // the real count, now that it is known
    record["result"] = resultJson(config, result);
    if (o.write_runs) {
      const cv::Mat frame = scenario.view(0.5 * scenario.duration_s()).frame;
      writeRunOutputs((fs::path(o.out_dir) / "runs" / run.id).string(), config, result, frame);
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

/// Appends whole lines to runs.jsonl with single O_APPEND writes: a kill cannot tear one; a
/// full disk can, and the torn line is dropped by the next --resume (readRuns ignores it).
class RunsLog {
 public:
  explicit RunsLog(const std::string& dir) : path_((fs::path(dir) / "runs.jsonl").string()) {
    createFolder(dir);
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(fmt::format("{}: cannot write: {}", path_, std::strerror(errno)));
  }
  ~RunsLog() { ::close(fd_); }
  void append(const nlohmann::json& record) {
    const std::string line = record.dump() + "\n";
    std::lock_guard<std::mutex> lock(mutex_);
    const ssize_t n = ::write(fd_, line.data(), line.size());
    if (n != ssize_t(line.size())) {
      throw OutputError(fmt::format("{}: cannot write: {}", path_, n < 0 ? std::strerror(errno) : "disk full"));
    }
  }

 private:
  std::string path_;
  int fd_;
  std::mutex mutex_;
};

/// `count` workers running `work`, as threads or as forked processes (llvmpipe serialises the
/// contexts of one process on one rasteriser: only processes render side by side).
class WorkerPool {
 public:
  WorkerPool(int count, bool processes, const std::function<void()>& work) {
    for (int k = 0; k < count; ++k) {
      if (!processes) {
        ++running_threads_;
        threads_.emplace_back([this, work] {  // a copy: the caller's function may be a temporary
          work();
          --running_threads_;
        });
        continue;
      }
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("runBatch(): cannot fork a worker process");
      if (pid == 0) {  // the worker: no return into the caller's stack, no exit handlers
        // One core's worth each: llvmpipe's own threads would only contend with the other
        // workers (read when the worker makes its first GL context; the user's value wins).
        ::setenv("LP_NUM_THREADS", "0", 0);
        int code = 0;
        try {
          work();
        } catch (...) {
          code = 3;
        }
        ::_exit(code);
      }
      children_.push_back(pid);
    }
  }
  ~WorkerPool() { join(); }

  bool running() {
    if (!processes()) return running_threads_ > 0;
    reap(WNOHANG);
    return !children_.empty();
  }
  /// Asks worker processes to stop (threads see the cancel flag themselves).
  void cancel() {
    for (pid_t pid : children_) ::kill(pid, SIGTERM);
  }
  /// Waits for every worker; describes the first that did not end well ("" when all did).
  std::string join() {
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
    reap(0);
    return died_;
  }

 private:
  bool processes() const { return threads_.empty(); }
  void reap(int flags) {
    for (auto it = children_.begin(); it != children_.end();) {
      int status = 0;
      const pid_t r = ::waitpid(*it, &status, flags);
      if (r == 0) {
        ++it;
        continue;
      }
      if (r == *it && died_.empty() && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        died_ = WIFSIGNALED(status) ? fmt::format("a worker process died of signal {}", WTERMSIG(status))
                                    : fmt::format("a worker process failed (exit {})", WEXITSTATUS(status));
      }
      it = children_.erase(it);
    }
  }
  std::vector<std::thread> threads_;
  std::atomic<int> running_threads_{0};
  std::vector<pid_t> children_;
  std::string died_;
};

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
    for (std::optional<size_t> i; !tally.stopped && (i = queue.next());) {
      if (o.cancel && o.cancel->load()) return;
      try {
        const nlohmann::json record = runOne(spec, *todo[*i], o, tally);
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

double CellValues::mean() const {
  double sum = 0;
  for (double v : values_m) sum += v;
  return values_m.empty() ? 0.0 : sum / values_m.size();
}

double CellValues::spread() const {
  if (values_m.size() < 2) return 0.0;
  const double m = mean();
  double ss = 0;
  for (double v : values_m) ss += (v - m) * (v - m);
  return std::sqrt(ss / (values_m.size() - 1));
}

CellValues cellValues(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs,
                      const std::map<std::string, std::string>& labels, const std::string& estimator,
                      const std::string& metric) {
  CellValues out;
  const double ground_truth = spec.reference && metric == "distance_m" ? spec.reference->ground_truth_m : 0.0;
  for (const auto& [id, j] : runs) {
    const auto run_labels = j.value("labels", nlohmann::json::object());
    const bool matches = std::all_of(labels.begin(), labels.end(), [&](const auto& kv) {
      return run_labels.value(kv.first, std::string()) == kv.second;
    });
    if (!matches) continue;
    if (j.value("status", "") != "ok") {
      ++out.failed;
      continue;
    }
    const nlohmann::json& result = j["result"];
    double d = result["estimators"][estimator][metric].get<double>();
    if (ground_truth > 0) d *= ground_truth / result["truth_distance_m"].get<double>();
    out.values_m.push_back(d);
  }
  return out;
}

const BatchAxis* findAxis(const BatchSpec& spec, const std::string& name) {
  for (const BatchAxis& a : spec.axes)
    if (a.name == name) return &a;
  return nullptr;
}

BatchTables makeTables(const BatchSpec& spec, const std::map<std::string, nlohmann::json>& runs) {
  const BatchAxis* rows = findAxis(spec, spec.table_rows);
  const BatchAxis* cols = findAxis(spec, spec.table_columns);
  BatchTables t;
  if (!rows || !cols) return t;
  // Estimators seen in the results, in name order.
  std::set<std::string> estimators;
  for (const auto& [id, j] : runs)
    if (j.contains("result")) for (const auto& [name, v] : j["result"]["estimators"].items()) estimators.insert(name);
  std::vector<std::string> variants;
  for (const BatchVariant& v : spec.variants) variants.push_back(v.name);

  t.markdown = fmt::format("| {} | estimator |", rows->name);
  for (const std::string& c : cols->labels) t.markdown += fmt::format(" {} |", c);
  t.markdown += "\n|---|---|";
  for (size_t i = 0; i < cols->labels.size(); ++i) t.markdown += "---|";
  t.markdown += "\n";
  t.csv = "variant,row,estimator,column,mean_m,spread_m,runs,failed,reference_m,error_m,value\n";
  for (const std::string& variant : variants) {
    for (const std::string& row : rows->labels) {
      for (const std::string& est : estimators) {
        const std::string row_name = variant.empty() ? row : variant + " / " + row;
        t.markdown += fmt::format("| {} | {} |", row_name, est);
        for (const std::string& col : cols->labels) {
          const CellValues cell_values =
              cellValues(spec, runs, {{rows->name, row}, {cols->name, col}, {"variant", variant}}, est,
                         spec.table_value);
          const std::vector<double>& values = cell_values.values_m;
          const int failed = cell_values.failed;
          const double mean = cell_values.mean(), spread = cell_values.spread();
          std::optional<double> ref;
          if (spec.reference && spec.reference->estimator == est && spec.reference->cells.count(row) &&
              spec.reference->cells.at(row).count(col)) {
            ref = spec.reference->cells.at(row).at(col);
          }
          std::string cell = values.empty() ? "—" : fmt::format("{:.2f}", mean);
          if (values.size() > 1) cell += fmt::format(" ± {:.2f}", spread);
          if (ref && !values.empty()) cell += fmt::format(" (field {:.2f}, {:+.2f})", *ref, mean - *ref);
          if (failed) cell += fmt::format(" [{} failed]", failed);
          t.markdown += " " + cell + " |";
          t.csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", variant, row, est, col,
                               values.empty() ? "" : fmt::format("{:.4f}", mean),
                               values.empty() ? "" : fmt::format("{:.4f}", spread), values.size(), failed,
                               ref ? fmt::format("{:.4f}", *ref) : "",
                               ref && !values.empty() ? fmt::format("{:.4f}", mean - *ref) : "", spec.table_value);
        }
        t.markdown += "\n";
      }
    }
  }
  t.markdown += spec.table_value == "error_m" ? "\nError in metres (the estimate − the run's own truth)" : "\nDistance in metres";
  t.markdown += ": the mean over a cell's runs, ± their sample standard deviation where "
                "there are several (seeds), and the field value with the difference where the batch has a reference.\n";
  if (spec.reference && spec.reference->ground_truth_m > 0) {
    t.markdown += fmt::format("Each run's distance is scaled to the reference's {} m (× {} m / the run's own truth).\n",
                              spec.reference->ground_truth_m, spec.reference->ground_truth_m);
  }
  return t;
}

BatchSpec loadBatch(const std::string& path) {
  return reportingYamlShape(path, [&] { return loadBatchUnchecked(path); });
}

}  // namespace tunnelsim::sim
