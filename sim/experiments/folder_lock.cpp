#include "sim/experiments/folder_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "sim/run/run_output.hpp"

namespace tunnelsim::sim {
namespace {

flock wholeFile(short type) {
  flock f{};
  f.l_type = type;
  f.l_whence = SEEK_SET;
  return f;  // l_start = l_len = 0: the whole file
}

/// The holder's process id as it wrote it ("" when it has not yet).
std::string holderOf(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid(text, n > 0 ? size_t(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir) {
  createFolder(dir);
  const std::string path = (std::filesystem::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  flock f = wholeFile(F_WRLCK);
  if (::fcntl(fd_, F_OFD_SETLK, &f) != 0) {
    const int error = errno;
    const std::string holder = holderOf(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error != EACCES && error != EAGAIN) {
      throw OutputError(fmt::format("{}: cannot lock: {}", path, std::strerror(error)));
    }
    throw FolderBusy(fmt::format("{}: another tunnelsim ({}) is writing this folder; wait for it to end, or "
                                 "give another --out",
                                 dir, holder.empty() ? "a process just starting" : "process " + holder));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
    ::close(fd_);
    throw OutputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  // Emptied before it is let go: a finished folder holds the same bytes whoever wrote it.
  if (::ftruncate(fd_, 0) != 0) {
    // a full or read-only disk: the lock goes anyway, and a later holder rewrites the file
  }
  ::close(fd_);
}

}  // namespace tunnelsim::sim
