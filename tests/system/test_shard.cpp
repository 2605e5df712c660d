// `dicamp run --shard I/N` (issue 13, job arrays without MPI): a stable partition of the case
// ids, one folder (and store) per shard, read together by `dicamp post A B ...`, which equals
// post on a single run of the whole campaign. A folder holds one shard only; two folders with
// one shard, or overlapping ones, are refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "campaign/io/campaign_store.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

// The CSV and SVG tables of a post set (MANIFEST and post.h5 name the folders).
std::map<std::string, std::string> tables(const std::string& post_dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(post_dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".csv" || ext == ".svg") m[e.path().filename().string()] = slurp(e.path().string());
  }
  return m;
}

constexpr const char* kPost =
    "[[spectrum]]\nchannel = \"gear.nose.oleo.force\"\nrange_bins = { lo = 0.0, hi = 80.0e3, n = "
    "20 }\n"
    "mean_bins = { lo = 0.0, hi = 100.0e3, n = 20 }\n"
    "[[polar]]\nchannel = \"gear.nose.oleo.force\"\n";

}  // namespace

TEST(Shard, ShardsPartitionTheCampaignAndPostReadsThemTogether) {
  const std::string dir = scratch_dir("shard");
  write_text(dir + "/c.toml", tiny_campaign("shard", 4, 3, 2.0));
  write_text(dir + "/post.toml", kPost);
  ASSERT_EQ(run_dicamp("run c.toml --out whole -j 2", dir).exit_code, 0);
  std::set<std::string> seen;
  std::size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const auto r = run_dicamp(
        "run c.toml --out s" + std::to_string(i) + " -j 2 --shard " + std::to_string(i) + "/3",
        dir);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    for (const auto& f : result_files(dir + "/s" + std::to_string(i))) {
      EXPECT_TRUE(seen.insert(f).second) << f << " in two shards";
      ++total;
    }
    // Resuming a shard runs nothing: the partition does not move.
    const auto again = run_dicamp(
        "run c.toml --out s" + std::to_string(i) + " -j 2 --shard " + std::to_string(i) + "/3",
        dir);
    EXPECT_NE(again.out.find("ran 0 cases"), std::string::npos) << again.out;
  }
  EXPECT_EQ(total, 12u);
  const auto whole_files = result_files(dir + "/whole");
  EXPECT_EQ(std::set<std::string>(whole_files.begin(), whole_files.end()), seen);
  ASSERT_EQ(run_dicamp("post whole --config post.toml", dir).exit_code, 0);
  const auto p = run_dicamp("post s0 s1 s2 --config post.toml --out together", dir);
  ASSERT_EQ(p.exit_code, 0) << p.out << p.err;
  EXPECT_NE(p.out.find("12 cases read"), std::string::npos) << p.out;
  EXPECT_EQ(tables(dir + "/together/post"), tables(dir + "/whole/post"));
  // Two of the three: the third shard's cases are pending, not silently absent.
  const auto part = run_dicamp("post s0 s1 --config post.toml --out part", dir);
  EXPECT_EQ(part.exit_code, 0) << part.err;
  EXPECT_EQ(part.out.find("12 cases read"), std::string::npos) << part.out;
  EXPECT_NE(part.out.find(" pending"), std::string::npos) << part.out;
}

TEST(Shard, MixedShardsAreRefusedByName) {
  const std::string dir = scratch_dir("shard_mixed");
  write_text(dir + "/c.toml", tiny_campaign("mixed", 2, 2, 1.0));
  write_text(dir + "/post.toml", kPost);
  ASSERT_EQ(run_dicamp("run c.toml --out s0 -j 1 --shard 0/2", dir).exit_code, 0);
  // Another shard, or the whole campaign, into the same folder.
  const auto other = run_dicamp("run c.toml --out s0 -j 1 --shard 1/2", dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds shard 0/2, not shard 1/2"), std::string::npos) << other.err;
  const auto whole = run_dicamp("run c.toml --out s0 -j 1", dir);
  EXPECT_EQ(whole.exit_code, 2);
  EXPECT_NE(whole.err.find("holds shard 0/2, not the whole campaign"), std::string::npos)
      << whole.err;
  // One folder twice; a whole run beside one of its shards.
  const auto twice = run_dicamp("post s0 s0 --config post.toml --out p1", dir);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("both hold shard 0/2"), std::string::npos) << twice.err;
  ASSERT_EQ(run_dicamp("run c.toml --out all -j 1", dir).exit_code, 0);
  const auto overlap = run_dicamp("post all s0 --config post.toml --out p2", dir);
  EXPECT_EQ(overlap.exit_code, 2);
  EXPECT_NE(overlap.err.find("the folders' shards overlap"), std::string::npos) << overlap.err;
  EXPECT_FALSE(fs::exists(dir + "/p1/post"));
  EXPECT_FALSE(fs::exists(dir + "/p2/post"));
  // Malformed specs.
  for (const char* bad : {"2/2", "1/0", "a/b", "1", "-1/2"}) {
    const auto r = run_dicamp(std::string("run c.toml --out bad -j 1 --shard ") + bad, dir);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("expected I/N"), std::string::npos) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}
