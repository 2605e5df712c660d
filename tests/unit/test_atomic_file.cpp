#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using dicamp::InputError;
using dicamp::RunError;
using namespace dicamp::campaign;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "atomic_file" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_entries(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST(AtomicFile, TempIsNextToFinalWithPidAndCounter) {
  const std::string dir = scratch("naming");
  AtomicFile a(dir + "/out.csv");
  AtomicFile b(dir + "/out.csv");
  const std::string prefix = dir + "/out.csv.tmp-" + std::to_string(::getpid()) + "-";
  EXPECT_EQ(a.temp_path().rfind(prefix, 0), 0u) << a.temp_path();
  EXPECT_NE(a.temp_path(), b.temp_path());
  EXPECT_TRUE(fs::exists(a.temp_path()));
  EXPECT_EQ(a.final_path(), dir + "/out.csv");
}

TEST(AtomicFile, TempRemovedOnScopeExitWithoutCommit) {
  const std::string dir = scratch("abandon");
  std::string temp;
  {
    AtomicFile f(dir + "/result.txt");
    temp = f.temp_path();
    f.write("partial");
    EXPECT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir + "/result.txt"));
  EXPECT_EQ(count_entries(dir), 0);
}

TEST(AtomicFile, AbandonedWriteLeavesPreviousVersionIntact) {
  const std::string dir = scratch("keep_old");
  write_file_atomically(dir + "/a.txt", "old");
  try {
    AtomicFile f(dir + "/a.txt");
    f.write("new but unfinished");
    throw std::runtime_error("simulated crash");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(dir + "/a.txt"), "old");
  EXPECT_EQ(count_entries(dir), 1);
}

TEST(AtomicFile, CommittedContentIsThere) {
  const std::string dir = scratch("commit");
  AtomicFile f(dir + "/result.txt");
  f.write("hello ");
  f.write("world\n");
  f.commit();
  EXPECT_TRUE(f.committed());
  EXPECT_EQ(slurp(dir + "/result.txt"), "hello world\n");
  EXPECT_FALSE(fs::exists(f.temp_path()));
  EXPECT_THROW(f.commit(), RunError);
}

TEST(AtomicFile, CommitCoversBytesWrittenByPath) {
  // The HDF5 pattern: another library writes the temporary by name.
  const std::string dir = scratch("by_path");
  AtomicFile f(dir + "/data.bin");
  {
    std::ofstream out(f.temp_path(), std::ios::binary | std::ios::trunc);
    out << "written by path";
  }
  f.commit();
  EXPECT_EQ(slurp(dir + "/data.bin"), "written by path");
}

TEST(AtomicFile, ReplacesExistingFile) {
  const std::string dir = scratch("replace");
  write_file_atomically(dir + "/x.txt", "first");
  write_file_atomically(dir + "/x.txt", "second");
  EXPECT_EQ(slurp(dir + "/x.txt"), "second");
  EXPECT_EQ(count_entries(dir), 1);
}

TEST(AtomicFile, MoveTransfersOwnership) {
  const std::string dir = scratch("move");
  AtomicFile a(dir + "/m.txt");
  const std::string temp = a.temp_path();
  {
    AtomicFile b(std::move(a));
    b.write("moved");
    b.commit();
  }
  EXPECT_EQ(slurp(dir + "/m.txt"), "moved");
  EXPECT_FALSE(fs::exists(temp));
}

TEST(AtomicFile, NonexistentDirectoryThrowsRunErrorWithPath) {
  const std::string dir = scratch("missing");
  const std::string target = dir + "/no/such/dir/out.h5";
  try {
    AtomicFile f(target);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(write_file_atomically(target, "x"), RunError);
}

TEST(AtomicFile, PathBelowARegularFileThrowsRunError) {
  const std::string dir = scratch("notdir");
  write_file_atomically(dir + "/plain", "x");
  try {
    AtomicFile f(dir + "/plain/out.csv");
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/plain/out.csv"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, UnwritableDirectoryThrowsRunErrorWithPath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const std::string dir = scratch("readonly");
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
  try {
    AtomicFile f(dir + "/out.csv");
    ::chmod(dir.c_str(), 0755);
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    ::chmod(dir.c_str(), 0755);
    EXPECT_NE(std::string(e.what()).find(dir + "/out.csv"), std::string::npos) << e.what();
  }
}

TEST(ReadInputFile, MissingFileIsInputError) {
  const std::string dir = scratch("read");
  try {
    read_input_file(dir + "/absent.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "no such file: " + dir + "/absent.toml");
  }
  EXPECT_THROW(read_input_file(dir), InputError);  // a directory
  write_file_atomically(dir + "/f.txt", std::string("a\0b", 3));
  EXPECT_EQ(read_input_file(dir + "/f.txt"), std::string("a\0b", 3));
}

TEST(Checksum, Fnv1a64KnownVectors) {
  // Reference values of the FNV-1a 64-bit hash (Fowler/Noll/Vo test suite).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));
  EXPECT_EQ(bytes_checksum(""), "fnv1a64:cbf29ce484222325");
}

TEST(Checksum, FileChecksumDetectsTruncationAndCorruption) {
  const std::string dir = scratch("checksum");
  std::string content;
  for (int i = 0; i < 300000; ++i) content += static_cast<char>(i * 7 % 251);
  content += std::string(2 << 20, 'z');  // span several 1 MiB read chunks
  write_file_atomically(dir + "/case.h5", content);
  const std::string sum = file_checksum(dir + "/case.h5");
  EXPECT_EQ(sum, bytes_checksum(content));
  EXPECT_EQ(sum.size(), 8u + 16u);

  write_file_atomically(dir + "/case.h5", content.substr(0, content.size() - 1));
  EXPECT_NE(file_checksum(dir + "/case.h5"), sum);
  std::string flipped = content;
  flipped[12345] ^= 0x01;
  write_file_atomically(dir + "/case.h5", flipped);
  EXPECT_NE(file_checksum(dir + "/case.h5"), sum);

  EXPECT_THROW(file_checksum(dir + "/absent"), RunError);
}
