// The output folder's lock (campaign/io/folder_lock.hpp): a second holder is refused naming the
// first; the lock of a process that died is taken over; released locks can be taken again.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

#include "campaign/io/folder_lock.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;

namespace {

std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(DICAMP_TEST_TMP) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(FolderLock, SecondHolderIsRefusedNamingTheFirst) {
  const std::string dir = fresh_dir("folder_lock_busy");
  const FolderLock first(dir, "dicamp run c.toml --out out");
  // flock locks belong to open file descriptions: a second open in this process conflicts
  // exactly as another process's would.
  try {
    FolderLock second(dir, "dicamp run other.toml --out out");
    FAIL() << "the second lock was granted";
  } catch (const FolderBusy& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("in use by host "), std::string::npos) << m;
    EXPECT_NE(m.find("PID " + std::to_string(::getpid())), std::string::npos) << m;
    EXPECT_NE(m.find("dicamp run c.toml --out out"), std::string::npos) << m;
    EXPECT_NE(m.find("since 20"), std::string::npos) << m;
  }
}

TEST(FolderLock, ReleasedLockCanBeTakenAgain) {
  const std::string dir = fresh_dir("folder_lock_release");
  { const FolderLock a(dir, "first"); }
  EXPECT_NO_THROW(FolderLock(dir, "second"));
}

// A holder killed with SIGKILL leaves its lock file; the kernel has released the lock, so the
// next run takes it (stale lock of a dead process recovered, nothing to clean by hand).
TEST(FolderLock, DeadHoldersLockIsTakenOver) {
  const std::string dir = fresh_dir("folder_lock_dead");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const FolderLock held(dir, "child");
    const char c = 'x';
    (void)!::write(ready[1], &c, 1);
    ::pause();
    ::_exit(0);
  }
  char c;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_THROW(FolderLock(dir, "parent while the child lives"), FolderBusy);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(fs::exists(FolderLock::lock_path(dir)));
  EXPECT_NO_THROW(FolderLock(dir, "parent after the child died"));
  ::close(ready[0]);
  ::close(ready[1]);
}
