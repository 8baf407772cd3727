#include "sim/experiments/worker_pool.hpp"

#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>

namespace tunnelsim::sim {

WorkerPool::WorkerPool(int count, bool processes, const std::function<void()>& work) {
  const pid_t parent = ::getpid();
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
      // Killed with its parent (a kill -9 of the batch leaves no worker writing records); a
      // parent already gone before this took effect ends the worker at once.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(3);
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

WorkerPool::~WorkerPool() { join(); }

bool WorkerPool::running() {
  if (!processes()) return running_threads_ > 0;
  reap(WNOHANG);
  return !children_.empty();
}

void WorkerPool::cancel() {
  for (pid_t pid : children_) ::kill(pid, SIGTERM);
}

std::string WorkerPool::join() {
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  reap(0);
  return died_;
}

void WorkerPool::reap(int flags) {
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

}  // namespace tunnelsim::sim
