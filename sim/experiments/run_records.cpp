#include "sim/experiments/run_records.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "sim/run/run_output.hpp"

namespace tunnelsim::sim {

namespace fs = std::filesystem;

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

RunsLog::RunsLog(const std::string& dir) : path_((fs::path(dir) / "runs.jsonl").string()) {
  createFolder(dir);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(fmt::format("{}: cannot write: {}", path_, std::strerror(errno)));
}

RunsLog::~RunsLog() { ::close(fd_); }

void RunsLog::append(const nlohmann::json& record) {
  const std::string line = record.dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != ssize_t(line.size())) {
    throw OutputError(fmt::format("{}: cannot write: {}", path_, n < 0 ? std::strerror(errno) : "disk full"));
  }
}

}  // namespace tunnelsim::sim
