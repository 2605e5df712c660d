// The exclusive lock of a campaign output folder: one `dicamp run` (or one `dicamp post` writing
// there) at a time. Two runs on one folder reset each other's running cases, delete each
// other's temporaries and compute cases twice; the second one is refused instead.
//
// Mechanism: flock(LOCK_EX | LOCK_NB) on <dir>/.dicamp-lock, held for the object's life. The
// kernel drops the lock when its holder exits or is killed, so the lock of a dead process is
// never stale: the next run simply takes it (the file itself stays; removing it would let a
// waiting and a new process lock two different files). The holder writes its host, PID, start
// time and command line into the file for the refusal message.
//
// Network file systems: on NFS (v4, or v3 with NLM) Linux maps flock to POSIX byte-range locks,
// which the server arbitrates across clients, so the lock holds between nodes; Lustre needs the
// `flock` mount option (with `localflock` it only excludes processes of one node, without either
// flock fails: that is reported as such, naming the folder). Only rank 0 of an MPI run takes it.
#pragma once

#include <string>

#include "core/error.hpp"

namespace dicamp::campaign {

// Another process holds the folder: an input error (exit 2) naming the holder.
class FolderBusy : public InputError {
 public:
  using InputError::InputError;
};

class FolderLock {
 public:
  // Takes the lock of `dir` (which must exist) for `command`; throws FolderBusy naming the
  // holder, or RunError when the file system cannot lock.
  FolderLock(const std::string& dir, const std::string& command);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static std::string lock_path(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace dicamp::campaign
