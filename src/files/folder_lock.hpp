#pragma once
// One run at a time in an output folder: an exclusive advisory lock (flock) on the folder's
// `.meltdem.lock`, held for the run's lifetime. The kernel drops it when the process ends in
// any way (a crash or SIGKILL included), so a stale lock never blocks the next run. The file
// holds the holder's pid, host and start time, for the message of the run that is refused.
// Plain file I/O on the calling process (rank 0); the caller shares the outcome.
#include <string>

namespace meltdem::io {

class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&& o) noexcept;
  ~FolderLock();
  // Takes the lock of `folder` (which must exist). Returns "" when taken, else why not: held
  // by another run (its pid, host and start as it wrote them), or the system's words.
  std::string acquire(const std::string& folder);
  bool held() const { return fd_ >= 0; }

 private:
  void release();
  int fd_ = -1;
};

}  // namespace meltdem::io
