#include "campaign/io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string read_all(int fd) {
  std::string out;
  char buf[4096];
  for (off_t off = 0;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, off);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    off += n;
    if (out.size() > 65536) break;
  }
  return out;
}

// "host h, PID p, since t: command" from the holder's lines (key=value).
std::string describe_holder(const std::string& text) {
  auto field = [&](const std::string& key) {
    const auto pos = text.find(key + "=");
    if (pos == std::string::npos) return std::string("?");
    const auto start = pos + key.size() + 1;
    return text.substr(start, text.find('\n', start) - start);
  };
  if (text.empty()) return "a process that has not yet written its name";
  return "host " + field("host") + ", PID " + field("pid") + ", since " + field("started") + ": " +
         field("command");
}

}  // namespace

std::string FolderLock::lock_path(const std::string& dir) {
  return (fs::path(dir) / ".dicamp-lock").string();
}

FolderLock::FolderLock(const std::string& dir, const std::string& command) {
  const std::string path = lock_path(dir);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw RunError(path + ": cannot open the folder's lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_all(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw FolderBusy(
          dir + ": the folder is in use by " + describe_holder(holder) +
          " (one run or post at a time; wait for it, or stop it: its results are kept)");
    throw RunError(path + ": cannot lock the folder (" + std::strerror(err) +
                   "): the file system does not support flock (Lustre: mount with -o flock)");
  }
  const std::string info = "host=" + host_name() + "\npid=" + std::to_string(::getpid()) +
                           "\nstarted=" + now_utc() + "\ncommand=" + command + "\n";
  // Best effort: the lock holds whether or not the description could be written.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, info.data(), info.size(), 0);
    (void)n;
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace dicamp::campaign
