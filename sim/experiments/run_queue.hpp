#pragma once
// The order a batch's workers take its runs in: the longest first, as far as the batch has
// learnt. A run's cost is unknown until it has run (the auto exposure sets the frame rate), but
// runs that differ only in their seed cost alike. So the first run of each such group goes
// first, in matrix order, and then the others, those of the group whose run took the most frames
// first (a group still running its first counts as longest): the batch ends on short runs
// instead of one worker idling through a long one. Lock-free and in shared memory, so that
// forked worker processes take from one queue.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace tunnelsim::sim {

class RunQueue {
 public:
  /// `group_of[i]`: run i's group (runs that cost alike), runs in the order to start them in;
  /// `known_frames[g]`: what group g's runs took before (a resumed batch's), 0 or absent if unknown.
  explicit RunQueue(const std::vector<size_t>& group_of, const std::vector<int64_t>& known_frames = {});
  ~RunQueue();
  RunQueue(const RunQueue&) = delete;
  RunQueue& operator=(const RunQueue&) = delete;

  /// The next run to start, or nothing when every run has been taken.
  std::optional<size_t> next();
  /// Run i is done, having taken `frames` frames (0: it failed, and teaches nothing).
  void finished(size_t i, int64_t frames);

 private:
  struct Shared;
  std::vector<size_t> group_of_;
  std::vector<size_t> leaders_;                 ///< each unknown group's first run, in order
  std::vector<std::vector<size_t>> followers_;  ///< each group's other runs, in order
  std::vector<size_t> open_groups_;             ///< the groups that have followers
  Shared* shared_ = nullptr;
  size_t bytes_ = 0;
};

}  // namespace tunnelsim::sim
