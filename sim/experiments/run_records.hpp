#pragma once
// A batch folder's record of its runs: runs.jsonl, a line per finished run, appended whole so
// that no kill can tear one, and rewritten in matrix order at the end.

#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

namespace tunnelsim::sim {

/// The runs.jsonl records of a folder, by id (a torn last line is ignored).
std::map<std::string, nlohmann::json> readRuns(const std::string& dir);
/// Writes records in matrix order (by "index"), atomically.
void writeRuns(const std::string& dir, const std::map<std::string, nlohmann::json>& runs);

/// Appends whole lines to runs.jsonl with single O_APPEND writes: a kill cannot tear one; a
/// full disk can, and the torn line is dropped by the next --resume (readRuns ignores it).
class RunsLog {
 public:
  /// Opens (creates) dir/runs.jsonl for appending; throws OutputError.
  explicit RunsLog(const std::string& dir);
  ~RunsLog();
  RunsLog(const RunsLog&) = delete;
  RunsLog& operator=(const RunsLog&) = delete;
  /// Thread-safe; throws OutputError when the line could not be written whole.
  void append(const nlohmann::json& record);

 private:
  std::string path_;
  int fd_;
  std::mutex mutex_;
};

}  // namespace tunnelsim::sim
