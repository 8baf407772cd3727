// One writer per output folder, and batches stopped by a signal: the CLI started as a process
// (an argument vector, no shell), signalled and waited for as a user's terminal or a scheduler
// would.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

extern char** environ;

namespace tunnelsim {
namespace {

namespace fs = std::filesystem;
using test::slurp;

/// The CLI as a child process, its output into files.
class Cli {
 public:
  Cli(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
    std::vector<std::string> argv{TUNNELSIM_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c;
    for (std::string& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int error = posix_spawn(&pid_, c[0], &files, nullptr, c.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    if (error != 0) pid_ = -1;
  }
  pid_t pid() const { return pid_; }
  /// The exit code (128 + the signal when it died of one).
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
};

size_t lines(const fs::path& file) {
  const std::string text = slurp(file);
  return size_t(std::count(text.begin(), text.end(), '\n'));
}

/// Polls until `ready` or 60 s have passed.
template <class F>
bool waitFor(F ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ready()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// Every file of `a` in `b` with the same bytes, and no other file in `b`.
void expectSameFolder(const fs::path& a, const fs::path& b) {
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(slurp(entry.path()), slurp(b / rel)) << rel;
    ++files;
  }
  size_t other = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) other += entry.is_regular_file();
  EXPECT_EQ(files, other);
}

class Batches : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::freshTestDir("tunnelsim_batches");
    writeBatch(1.5);
  }
  /// Six runs (seeds 1–6) of the lit concrete floor, `distance_m` each.
  void writeBatch(double distance_m) {
    std::ofstream(dir_ / "batch.yaml") << "base: " << test::sourcePath("configs/floor_leds.yaml") << "\n"
                                       << "overrides: {trajectory.distance_m: " << distance_m << "}\n"
                                       << "matrix:\n  - {name: seed, key: seed, values: [1, 2, 3, 4, 5, 6]}\n"
                                       << "table: {rows: seed, columns: seed}\n";
  }
  std::vector<std::string> batch(const fs::path& out, std::vector<std::string> more = {}) {
    std::vector<std::string> args{"batch", (dir_ / "batch.yaml").string(), "--out", out.string()};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  int runToEnd(const std::vector<std::string>& args) { return Cli(args, dir_ / "o.txt", dir_ / "e.txt").wait(); }
  fs::path dir_;
};

TEST_F(Batches, ASecondWriterOnTheFolderExitsTwoAtOnceNamingItsHolderAndLosesNothing) {
  // A tune needs stored runs to get as far as its folder.
  std::ofstream(dir_ / "stored.yaml") << "base: " << test::sourcePath("configs/floor_leds.yaml") << "\n"
                                      << "overrides: {trajectory.distance_m: 0.3}\n"
                                      << "matrix:\n  - {name: seed, key: seed, values: [1, 2]}\n";
  ASSERT_EQ(runToEnd({"batch", (dir_ / "stored.yaml").string(), "--out", (dir_ / "stored").string()}), 0);
  std::ofstream(dir_ / "tune.yaml") << "runs: stored\nestimator: hold_last\n"
                                    << "parameters: [{key: quality_threshold, grid: [50, 100]}]\n";
  const fs::path out = dir_ / "runs";
  Cli first(batch(out, {"--jobs", "1"}), dir_ / "first.out", dir_ / "first.err");
  ASSERT_TRUE(waitFor([&] { return !slurp(out / ".lock").empty(); })) << "the first batch never took its folder";
  const auto start = std::chrono::steady_clock::now();
  for (const std::vector<std::string>& second :
       {batch(out, {"--jobs", "1"}), batch(out, {"--resume"}),
        {"tune", (dir_ / "tune.yaml").string(), "--out", out.string()}}) {
    Cli other(second, dir_ / "second.out", dir_ / "second.err");
    EXPECT_EQ(other.wait(), 2) << second[0];
    const std::string err = slurp(dir_ / "second.err");
    EXPECT_NE(err.find(out.string() + ": another tunnelsim (process " + std::to_string(first.pid()) + ")"),
              std::string::npos) << err;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << "refused at once, not after waiting";
  ASSERT_EQ(first.wait(), 0) << slurp(dir_ / "first.err");
  EXPECT_EQ(lines(out / "runs.jsonl"), 6u);
  EXPECT_EQ(runToEnd(batch(dir_ / "alone", {"--jobs", "2"})), 0);
  EXPECT_EQ(slurp(out / "runs.jsonl"), slurp(dir_ / "alone" / "runs.jsonl"));
  EXPECT_EQ(slurp(out / ".lock"), "") << "a finished folder's lock holds nothing";
}

/// Stopped by `signal` once a run is recorded: the exit code, what it says, and a --resume that
/// ends in the folder an uninterrupted batch writes.
void stopAndResume(Batches& t, const fs::path& dir, int signal, int expected_code,
                   const std::function<std::vector<std::string>(const fs::path&, std::vector<std::string>)>& batch,
                   const std::function<int(const std::vector<std::string>&)>& runToEnd) {
  const fs::path out = dir / "stopped";
  Cli running(batch(out, {"--jobs", "2"}), dir / "stopped.out", dir / "stopped.err");
  ASSERT_TRUE(waitFor([&] { return lines(out / "runs.jsonl") >= 1; })) << slurp(dir / "stopped.err");
  ::kill(running.pid(), signal);
  ASSERT_EQ(running.wait(), expected_code) << slurp(dir / "stopped.err");
  const std::string err = slurp(dir / "stopped.err");
  EXPECT_NE(err.find("stopped by " + std::string(signal == SIGINT ? "SIGINT" : "SIGTERM")), std::string::npos) << err;
  EXPECT_NE(err.find("--out " + out.string() + " --resume"), std::string::npos) << err;
  const size_t kept = lines(out / "runs.jsonl");
  EXPECT_GE(kept, 1u);
  EXPECT_LT(kept, 6u) << "stopped before the end";
  std::ifstream records(out / "runs.jsonl");
  for (std::string line; std::getline(records, line);) {
    EXPECT_EQ(nlohmann::json::parse(line).value("status", ""), "ok") << line;
  }
  EXPECT_EQ(runToEnd(batch(out, {"--jobs", "2", "--resume"})), 0);
  EXPECT_EQ(runToEnd(batch(dir / "uninterrupted", {"--jobs", "2"})), 0);
  expectSameFolder(dir / "uninterrupted", out);
  (void)t;
}

TEST_F(Batches, SigtermStopsTheWorkersKeepsEveryRecordAndResumeGivesTheUninterruptedFolder) {
  stopAndResume(*this, dir_, SIGTERM, 143, [this](auto out, auto more) { return batch(out, more); },
                [this](const auto& args) { return runToEnd(args); });
}

TEST_F(Batches, SigintStopsLikeCtrlCWithExit130) {
  stopAndResume(*this, dir_, SIGINT, 130, [this](auto out, auto more) { return batch(out, more); },
                [this](const auto& args) { return runToEnd(args); });
}

TEST_F(Batches, APlotStepThatFailsSaysSoAndKeepsEverythingElse) {
  writeBatch(0.3);
  const fs::path out = dir_ / "runs";
  ASSERT_EQ(runToEnd(batch(out, {"--jobs", "2"})), 0) << slurp(dir_ / "e.txt");
  fs::remove_all(out / "plots");
  std::ofstream(out / "plots") << "a file where the plots' folder goes\n";  // the plot step cannot write
  EXPECT_EQ(runToEnd(batch(out, {"--resume"})), 1);
  const std::string err = slurp(dir_ / "e.txt");
  EXPECT_NE(err.find("error: tools/plot_batch failed (exit 1); everything else is written"), std::string::npos) << err;
  EXPECT_EQ(err.find("matplotlib"), std::string::npos) << "blamed a missing matplotlib: " << err;
  EXPECT_EQ(lines(out / "runs.jsonl"), 6u);
  EXPECT_TRUE(fs::exists(out / "table.md"));
  EXPECT_TRUE(fs::exists(out / "contact_sheet.png"));
}

}  // namespace
}  // namespace tunnelsim
