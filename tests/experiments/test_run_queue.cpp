#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "sim/experiments/run_queue.hpp"

namespace tunnelsim::sim {
namespace {

std::vector<size_t> drain(RunQueue& q) {
  std::vector<size_t> order;
  while (auto i = q.next()) order.push_back(*i);
  return order;
}

TEST(RunQueue, FirstOfEachGroupInOrderThenTheLongestGroupsFirst) {
  // Three conditions × three seeds in matrix order (seed fastest): groups 0 0 0 1 1 1 2 2 2.
  RunQueue q({0, 0, 0, 1, 1, 1, 2, 2, 2});
  EXPECT_EQ(*q.next(), 0u);
  EXPECT_EQ(*q.next(), 3u);
  EXPECT_EQ(*q.next(), 6u);
  q.finished(0, 1000);   // short
  q.finished(3, 45000);  // long
  // Group 2's first is still running: it may be long, so its seeds go before the known ones.
  EXPECT_EQ(*q.next(), 7u);
  q.finished(6, 20000);
  EXPECT_EQ(drain(q), (std::vector<size_t>{4, 5, 8, 1, 2}));
  EXPECT_FALSE(q.next());
}

TEST(RunQueue, RunsWithoutSiblingsKeepTheirOrderAndAFailureTeachesNothing) {
  RunQueue q({0, 1, 2, 3});
  EXPECT_EQ(drain(q), (std::vector<size_t>{0, 1, 2, 3}));
  RunQueue r({0, 0, 1, 1});
  r.next(), r.next();
  r.finished(0, 0);  // failed: its group stays unknown, so it still counts as the longest
  r.finished(2, 500);
  EXPECT_EQ(drain(r), (std::vector<size_t>{1, 3}));
}

TEST(RunQueue, AGroupMeasuredBeforeAResumeNeedsNoFirstRun) {
  // Group 0 took 500 frames before the batch stopped; group 1 is new: its first run leads.
  RunQueue q({0, 0, 1, 1}, {500});
  EXPECT_EQ(*q.next(), 2u);
  EXPECT_EQ(*q.next(), 3u);  // group 1 still running its first: it may be the longer
  EXPECT_EQ(drain(q), (std::vector<size_t>{0, 1}));
  RunQueue r({0, 0, 1, 1}, {500, 0});
  EXPECT_EQ(*r.next(), 2u);
  r.finished(2, 100);  // shorter than group 0
  EXPECT_EQ(drain(r), (std::vector<size_t>{0, 1, 3}));
}

TEST(RunQueue, EveryRunIsTakenOnceByThreadsTogether) {
  std::vector<size_t> groups;
  for (size_t i = 0; i < 3000; ++i) groups.push_back(i / 3);
  RunQueue q(groups);
  std::vector<std::vector<size_t>> taken(4);
  std::vector<std::thread> threads;
  for (auto& mine : taken) {
    threads.emplace_back([&q, &mine] {
      while (auto i = q.next()) {
        mine.push_back(*i);
        q.finished(*i, int64_t(1 + *i % 7));
      }
    });
  }
  for (auto& t : threads) t.join();
  std::vector<size_t> all;
  for (const auto& mine : taken) all.insert(all.end(), mine.begin(), mine.end());
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), groups.size());
  for (size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], i);
}

TEST(RunQueue, AForkedWorkerTakesFromTheSameQueue) {
  RunQueue q({0, 0, 1, 1});
  EXPECT_EQ(*q.next(), 0u);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const auto i = q.next();                  // the child takes the next leader ...
    q.finished(0, 100);                       // ... and reports its parent's run as short
    ::_exit(i && *i == 2 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // Group 1 is still unknown and group 0 took 100 frames: group 1's follower comes first.
  EXPECT_EQ(drain(q), (std::vector<size_t>{3, 1}));
}

}  // namespace
}  // namespace tunnelsim::sim
