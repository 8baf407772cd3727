#pragma once
// Workers running one function side by side, as threads of this process or as forked worker
// processes (llvmpipe serialises the contexts of one process on one rasteriser: only
// processes render side by side).

#include <sys/types.h>

#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace tunnelsim::sim {

class WorkerPool {
 public:
  /// Starts `count` workers running `work`. A worker process ends with this one: it is killed
  /// when the process that forked it dies, so no orphan goes on writing.
  WorkerPool(int count, bool processes, const std::function<void()>& work);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  bool running();
  /// Asks worker processes to stop (threads see the cancel flag themselves).
  void cancel();
  /// Waits for every worker; describes the first that did not end well ("" when all did).
  std::string join();

 private:
  bool processes() const { return threads_.empty(); }
  void reap(int flags);

  std::vector<std::thread> threads_;
  std::atomic<int> running_threads_{0};
  std::vector<pid_t> children_;
  std::string died_;
};

}  // namespace tunnelsim::sim
