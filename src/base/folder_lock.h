// One writer per output folder. Every folder lfgen writes as a whole (a training run, a search,
// an experiment) is locked for as long as a process writes it: two `lfgen train --out D` started
// together would otherwise interleave their rows in one curve.csv.
//
// The lock is flock(2) on the file DIR/lfgen.lock, which holds the PID of the process that
// holds it (for the message of the one refused). The kernel drops the lock when its process
// ends however it ends (SIGKILL included), so a killed run never blocks the next one; the file
// itself stays. Within one process the lock is held per FolderLock object: a second FolderLock
// on a locked folder is refused as another process's would be.
#pragma once

#include <string>

namespace lfgen {

// Name of the lock file inside a locked folder.
inline constexpr const char* kLockFileName = "lfgen.lock";

class FolderLock {
 public:
  FolderLock() = default;  // holds nothing
  // Locks `dir` (which must exist). Throws lfgen::Error naming the folder and the PID of the
  // process that holds it when it is locked, or the reason when the lock file cannot be made.
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  bool held() const { return fd_ >= 0; }

 private:
  void release();
  int fd_ = -1;
};

}  // namespace lfgen
