#pragma once
// One writer per output folder: a batch, check, fit or tune holds its --out folder for its
// whole life, and a second one on the same folder is refused at once instead of losing records.

#include <stdexcept>
#include <string>

namespace tunnelsim::sim {

/// The folder is held by another writer: bad input (pick another folder or wait).
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An open-file-description lock on DIR/.lock, which holds the holder's process id while it is
/// held and nothing after. The kernel drops the lock when the holder ends, however it ends (a
/// kill -9 leaves no stale lock); worker processes forked by the holder hold it with it.
class FolderLock {
 public:
  /// Creates the folder if needed and takes it; throws FolderBusy naming the folder and the
  /// holder's process id, or OutputError when the folder cannot be written.
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace tunnelsim::sim
