#include "campaign/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void throw_run(const std::string& what, int err) {
  throw RunError(what + ": " + errno_text(err));
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

int open_retry(const char* path, int flags, mode_t mode = 0) {
  int fd;
  do {
    fd = ::open(path, flags | O_CLOEXEC, mode);
  } while (fd < 0 && errno == EINTR);
  return fd;
}

// fsync the file or directory at `path`; returns 0 or the errno.
int fsync_path(const std::string& path, bool directory) {
  const int fd = open_retry(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return errno;
  int err = 0;
  if (::fsync(fd) != 0) err = errno;
  ::close(fd);
  return err;
}

std::atomic<std::uint64_t> g_temp_counter{0};

}  // namespace

AtomicFile::AtomicFile(std::string final_path) : final_path_(std::move(final_path)) {
  if (final_path_.empty()) throw RunError("cannot write a file with an empty path");
  temp_path_ = final_path_ + ".tmp-" + std::to_string(::getpid()) + "-" +
               std::to_string(g_temp_counter.fetch_add(1));
  fd_ = open_retry(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd_ < 0) throw_run("cannot create temporary file " + temp_path_, errno);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : final_path_(std::move(other.final_path_)),
      temp_path_(std::move(other.temp_path_)),
      fd_(std::exchange(other.fd_, -1)),
      committed_(other.committed_) {
  other.committed_ = true;  // the moved-from object owns nothing to remove
  other.temp_path_.clear();
}

AtomicFile::~AtomicFile() {
  close_fd();
  if (!committed_ && !temp_path_.empty()) ::unlink(temp_path_.c_str());
}

void AtomicFile::close_fd() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (committed_) throw RunError(final_path_ + ": write after commit");
  if (fd_ < 0) throw RunError(temp_path_ + ": temporary file is not open for writing");
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_run("cannot write " + temp_path_, errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit(DirectorySync sync) {
  if (committed_) throw RunError(final_path_ + ": committed twice");
  if (fd_ >= 0) {
    const int fd = std::exchange(fd_, -1);
    // close() can report deferred write errors (NFS); treat them as failures.
    if (::close(fd) != 0 && errno != EINTR) throw_run("cannot close " + temp_path_, errno);
  }
  if (const int err = fsync_path(temp_path_, false)) throw_run("cannot fsync " + temp_path_, err);
  if (::rename(temp_path_.c_str(), final_path_.c_str()) != 0)
    throw_run("cannot rename " + temp_path_ + " to " + final_path_, errno);
  committed_ = true;
  if (sync == DirectorySync::skip) return;
  // The rename is done; a failed directory fsync means durability is unknown, so report it.
  const std::string dir = directory_of(final_path_);
  if (const int err = fsync_path(dir, true)) throw_run("cannot fsync directory " + dir, err);
}

void write_file_atomically(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

std::string read_input_file(const std::string& path) {
  const int fd = open_retry(path.c_str(), O_RDONLY);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError("no such file: " + path);
    throw InputError(path + ": cannot read: " + errno_text(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": cannot read: is a directory");
  }
  std::string out;
  if (st.st_size > 0) out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw InputError(path + ": cannot read: " + errno_text(err));
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state) {
  constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  for (const char c : bytes) {
    state ^= static_cast<unsigned char>(c);
    state *= kPrime;
  }
  return state;
}

std::string format_checksum(std::uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string bytes_checksum(std::string_view bytes) { return format_checksum(fnv1a64(bytes)); }

void read_file_blocks(const std::string& path, const std::string& what,
                      const std::function<void(std::string_view)>& on_block) {
  const int fd = open_retry(path.c_str(), O_RDONLY);
  if (fd < 0) throw_run("cannot open " + path + " " + what, errno);
  static constexpr std::size_t kBuf = 1 << 20;
  std::string buf(kBuf, '\0');
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), kBuf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw_run("cannot read " + path + " " + what, err);
    }
    if (n == 0) break;
    on_block(std::string_view(buf.data(), static_cast<std::size_t>(n)));
  }
  ::close(fd);
}

std::string file_checksum(const std::string& path) {
  std::uint64_t h = fnv1a64({});
  read_file_blocks(path, "for checksum", [&](std::string_view block) { h = fnv1a64(block, h); });
  return format_checksum(h);
}

}  // namespace dicamp::campaign
