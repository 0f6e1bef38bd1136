#include "base/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

namespace {

// The PID a holder wrote into the lock file; 0 when there is none (yet).
long read_holder(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return 0;
  char* end = nullptr;
  const long pid = std::strtol(buf, &end, 10);
  return end != buf && pid > 0 ? pid : 0;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kLockFileName).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error("cannot lock folder " + quote(dir) + ": cannot open " + quote(path) + " (" +
                std::strerror(errno) + "); check that the folder is writable");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err != EWOULDBLOCK) {
      ::close(fd);
      throw Error("cannot lock folder " + quote(dir) + " (" + std::strerror(err) +
                  "); is it on a filesystem without locks? choose another --out");
    }
    // The holder writes its PID just after it takes the lock: give it a moment to.
    long pid = read_holder(fd);
    for (int i = 0; pid == 0 && i < 50; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      pid = read_holder(fd);
    }
    ::close(fd);
    const std::string who = pid == 0            ? "another process"
                            : pid == ::getpid() ? "this process (PID " + std::to_string(pid) + ")"
                                                : "process " + std::to_string(pid);
    throw Error("folder " + quote(dir) + " is being written by " + who +
                ": wait for it to finish, or choose another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  // The PID is for messages only: a failure to write it does not stop the run.
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd, pid.data(), pid.size(), 0);
  }
  fd_ = fd;
}

FolderLock::~FolderLock() {
  release();
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void FolderLock::release() {
  if (fd_ < 0) return;
  ::close(fd_);  // closing the last descriptor drops the lock
  fd_ = -1;
}

}  // namespace lfgen
