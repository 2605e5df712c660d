// How a resume checks recorded results (campaign_store.hpp ResumeCheck): by size and
// modification time (a stat per file, so that resuming 100,000 results does not read them all
// on rank 0), a file whose time changed read whole; `--verify` reads every one. A damage that
// keeps size and time (bit rot, or a tool that restores the time) is then still named by post,
// which checks every result it reads by checksum, and `dicamp run --verify` recomputes it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

int ran(const std::string& out) {
  std::smatch m;
  return std::regex_search(out, m, std::regex("ran (\\d+) cases")) ? std::stoi(m[1]) : -1;
}

// Flips one byte of the stored case text in `f`, keeping its size, and, with keep_time, its
// modification time.
void damage(const std::string& f, bool keep_time) {
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  std::string bytes = slurp(f);
  const auto at = bytes.find("[case]");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 2] ^= 0x20;
  std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
  if (keep_time) {
    const struct timespec times[2] = {st.st_atim, st.st_mtim};
    ASSERT_EQ(::utimensat(AT_FDCWD, f.c_str(), times, 0), 0);
  }
}

}  // namespace

TEST(ResumeCheck, ChangedTimeIsReadWholeSameTimeIsLeftToPostAndVerify) {
  const std::string dir = scratch_dir("resume_check");
  write_text(dir + "/c.toml", tiny_campaign("resume", 2, 1, 1.0));
  ASSERT_EQ(run_dicamp("run c.toml --out out -j 1", dir).exit_code, 0);
  const auto files = result_files(dir + "/out");
  ASSERT_EQ(files.size(), 2u);

  // A damaged file with a new time: the plain resume reads it, re-queues and recomputes it.
  damage(dir + "/out/cases/" + files[0], false);
  const auto a = run_dicamp("run c.toml --out out -j 1", dir);
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(ran(a.out), 1) << a.out;
  EXPECT_NE(a.out.find("fails its checksum"), std::string::npos) << a.out;

  // Same size and time: the plain resume trusts the stat; post names the file; --verify
  // recomputes it; post is then clean.
  damage(dir + "/out/cases/" + files[1], true);
  const auto b = run_dicamp("run c.toml --out out -j 1", dir);
  EXPECT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ran(b.out), 0) << b.out;
  write_text(dir + "/post.toml", "[[polar]]\nchannel = \"gear.nose.oleo.force\"\n");
  const auto p = run_dicamp("post out --config post.toml", dir);
  EXPECT_EQ(p.exit_code, 1) << p.out << p.err;
  EXPECT_NE(p.err.find(fs::path(files[1]).stem().string()), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("dicamp run --verify"), std::string::npos) << p.err;
  const auto v = run_dicamp("run c.toml --out out -j 1 --verify", dir);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(ran(v.out), 1) << v.out;
  EXPECT_EQ(run_dicamp("post out --config post.toml", dir).exit_code, 0);
}
