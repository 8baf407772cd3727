#include "sim/experiments/run_queue.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <new>
#include <stdexcept>

namespace tunnelsim::sim {

/// What the workers share: where the leaders stand, and per group how many followers are taken
/// and the frames its first finished run took (0 while none has).
struct RunQueue::Shared {
  std::atomic<size_t> leaders_taken{0};
  std::atomic<size_t>* followers_taken;
  std::atomic<int64_t>* frames;
};
static_assert(std::atomic<size_t>::is_always_lock_free && std::atomic<int64_t>::is_always_lock_free);

RunQueue::RunQueue(const std::vector<size_t>& group_of, const std::vector<int64_t>& known_frames)
    : group_of_(group_of) {
  const size_t groups = group_of.empty() ? 0 : *std::max_element(group_of.begin(), group_of.end()) + 1;
  const auto known = [&](size_t g) { return g < known_frames.size() ? std::max<int64_t>(known_frames[g], 0) : 0; };
  followers_.resize(groups);
  std::vector<bool> led(groups, false);
  for (size_t i = 0; i < group_of.size(); ++i) {
    const size_t g = group_of[i];
    if (!led[g] && known(g) == 0) {  // a group already measured needs no first run to learn from
      led[g] = true;
      leaders_.push_back(i);
    } else {
      followers_[g].push_back(i);
    }
  }
  for (size_t g = 0; g < groups; ++g)
    if (!followers_[g].empty()) open_groups_.push_back(g);
  bytes_ = sizeof(Shared) + groups * (sizeof(std::atomic<size_t>) + sizeof(std::atomic<int64_t>));
  void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::runtime_error("RunQueue: cannot map the workers' shared queue");
  shared_ = new (p) Shared;
  auto* taken = reinterpret_cast<std::atomic<size_t>*>(static_cast<char*>(p) + sizeof(Shared));
  auto* frames = reinterpret_cast<std::atomic<int64_t>*>(taken + groups);
  for (size_t g = 0; g < groups; ++g) {
    new (taken + g) std::atomic<size_t>(0);
    new (frames + g) std::atomic<int64_t>(known(g));
  }
  shared_->followers_taken = taken;
  shared_->frames = frames;
}

RunQueue::~RunQueue() { ::munmap(shared_, bytes_); }

std::optional<size_t> RunQueue::next() {
  const size_t leader = shared_->leaders_taken++;
  if (leader < leaders_.size()) return leaders_[leader];
  for (;;) {
    // The open group that costs most: unknown (its first run still going) before any known.
    std::optional<size_t> best;
    int64_t best_frames = 0;
    for (size_t g : open_groups_) {
      if (shared_->followers_taken[g].load() >= followers_[g].size()) continue;
      const int64_t f = shared_->frames[g].load();
      const int64_t cost = f > 0 ? f : INT64_MAX;
      if (!best || cost > best_frames) best = g, best_frames = cost;
    }
    if (!best) return std::nullopt;
    const size_t k = shared_->followers_taken[*best]++;
    if (k < followers_[*best].size()) return followers_[*best][k];
    // Another worker took the group's last: choose again.
  }
}

void RunQueue::finished(size_t i, int64_t frames) {
  if (frames <= 0) return;
  int64_t unknown = 0;
  shared_->frames[group_of_.at(i)].compare_exchange_strong(unknown, frames);
}

}  // namespace tunnelsim::sim
