#pragma once
// Exclusive use of a study's output directory by one `halfcar run`: an advisory lock (flock)
// on <dir>/.halfcar.lock, held for the lifetime of the object. The kernel drops it when the
// process ends, even by kill -9, so a crashed run leaves no stale lock. A second run on the
// same directory is refused with the holder's pid, host and start time:
//   results/x: in use by another halfcar run (pid 4242 on host, since 2026-12-16T21:05:09Z)
#include <string>

namespace halfcar {

class OutputDirectoryLock {
 public:
  // Throws InputError naming the holder if another process holds the lock.
  explicit OutputDirectoryLock(const std::string& dir);
  ~OutputDirectoryLock();
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

  static constexpr const char* kFileName = ".halfcar.lock";

 private:
  int fd_ = -1;
};

}  // namespace halfcar
