// Post-processing you can rely on (issue "Post-processing you can rely on"): damaged results
// named, weights that follow the campaign as it now stands, the output set replaced whole, and
// campaign folders that post, report and status only read. Faults are injected: bytes flipped
// in result files, files truncated and deleted, post killed at every step of writing its set,
// a read-only bind mount, and the ten post.toml mistakes that used to crash or overwrite.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "campaign/io/campaign_store.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

// A copy of configs/ (the quickstart campaign and its aircraft and ship, by relative paths) in
// `dir`, so that tests can edit the campaign file in place.
// The records are cut from 120 s to 8 s and the headings from 7 to 4 (48 cases instead of 84):
// these tests are about post, and they run under the sanitizers too.
std::string copy_configs(const std::string& dir) {
  fs::copy(std::string(DICAMP_SOURCE_DIR) + "/configs", dir + "/configs",
           fs::copy_options::recursive);
  const std::string qs = dir + "/configs/quickstart.toml";
  std::string text = slurp(qs);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"duration_s = 120.0", "duration_s = 8.0"},
        {"values = [0, 30, 60, 90, 120, 150, 180]", "values = [0, 60, 120, 180]"}}) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from << " is no longer in configs/quickstart.toml";
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  write_text(qs, text);
  return dir + "/configs";
}

// Runs the quickstart campaign of `cfg` into `out` (exit 0 expected).
void run_quickstart(const std::string& cfg, const std::string& out) {
  const auto r = run_dicamp("run '" + cfg + "/quickstart.toml' --out '" + out + "' --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

// One quickstart run per test process (the sanitizer tier runs these tests too), copied into
// each test's folder: `out` gets the results, whose store records the shared campaign file.
void copy_of_quickstart_run(const std::string& out) {
  static const std::string base = [] {
    // Per process: ctest runs the tests of this file in parallel processes.
    const std::string b = scratch_dir("post_reliability_base_" + std::to_string(::getpid()));
    const std::string cfg = copy_configs(b);
    run_quickstart(cfg, b + "/out");
    return b + "/out";
  }();
  fs::copy(base, out, fs::copy_options::recursive);
}

// Every file of a folder (relative name -> bytes).
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path().string());
  return m;
}

// The post tables that must not depend on where the campaign lives: every CSV and SVG of the
// set (MANIFEST and post.h5 record paths).
std::map<std::string, std::string> tables(const std::string& post_dir) {
  std::map<std::string, std::string> m = snapshot(post_dir);
  for (auto it = m.begin(); it != m.end();)
    it = (it->first == "MANIFEST" || it->first == "post.h5") ? m.erase(it) : std::next(it);
  return m;
}

std::string first_result(const std::string& out) {
  for (const auto& e : fs::recursive_directory_iterator(out + "/cases"))
    if (e.path().extension() == ".h5") return e.path().string();
  return {};
}

void flip_byte(const std::string& file, std::size_t offset) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ 0x20);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

std::size_t offset_of(const std::string& file, const std::string& what) {
  const std::string bytes = slurp(file);
  const auto pos = bytes.find(what);
  EXPECT_NE(pos, std::string::npos) << what << " not in " << file;
  return pos == std::string::npos ? 0 : pos;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// A fault injected into one result file.
struct Fault {
  const char* name;
  void (*apply)(const std::string& file);
};

// The damage post must name with or without a store: one byte flipped in a dataset (the stored
// case text), in an attribute (the case id's value), in the superblock, in the seal
// (h5_io.hpp); the file cut to half its length.
std::vector<Fault> damaged_bytes() {
  return {
      {"dataset byte", [](const std::string& f) { flip_byte(f, offset_of(f, "[case]") + 2); }},
      {"attribute byte",
       [](const std::string& f) { flip_byte(f, offset_of(f, fs::path(f).stem().string()) + 3); }},
      {"superblock byte", [](const std::string& f) { flip_byte(f, offset_of(f, "\x89HDF") + 9); }},
      {"seal byte", [](const std::string& f) { flip_byte(f, offset_of(f, "fnv1a64:") + 8); }},
      {"truncated", [](const std::string& f) { fs::resize_file(f, fs::file_size(f) / 2); }},
  };
}

// `fault` applied to one result of a copy `out` of `ref`; post on it names that case, exits 1
// and leaves its post/ as it was. Returns the case id.
std::string expect_post_names_the_damage(const std::string& ref, const std::string& out,
                                         const Fault& fault, const std::string& post_toml) {
  fs::copy(ref, out, fs::copy_options::recursive);
  const std::string victim = first_result(out);
  const std::string id = fs::path(victim).stem().string();
  fault.apply(victim);
  const auto before = snapshot(out + "/post");
  const auto p = run_dicamp("post '" + out + "' --config '" + post_toml + "'");
  EXPECT_EQ(p.exit_code, 1) << p.out << p.err;
  EXPECT_NE(p.err.find(id), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("damaged or missing"), std::string::npos) << p.err;
  EXPECT_EQ(snapshot(out + "/post"), before) << "post must not write when a result is damaged";
  return id;
}

}  // namespace

// One byte flipped in a dataset (the stored case text), in an attribute (the case id's value),
// in the superblock, in the seal (h5_io.hpp); the file truncated; the file deleted: post and report
// name the case and the reason and exit 1, writing nothing; with --allow-missing they use the rest
// and state the excluded share. The untouched folder's tables are never silently replaced by other
// ones.
TEST(PostReliability, DamagedResultsAreNamedNeverUsed) {
  const std::string root = scratch_dir("post_damaged");
  const std::string cfg = copy_configs(root);
  const std::string post_toml = cfg + "/post_quickstart.toml";
  copy_of_quickstart_run(root + "/ref");
  ASSERT_EQ(run_dicamp("post '" + root + "/ref' --config '" + post_toml + "'").exit_code, 0);
  const auto ref_tables = tables(root + "/ref/post");
  std::vector<Fault> faults = damaged_bytes();
  faults.push_back({"deleted", [](const std::string& f) { fs::remove(f); }});
  int n = 0;
  for (const Fault& fault : faults) {
    SCOPED_TRACE(fault.name);
    const std::string out = root + "/f" + std::to_string(n++);
    const std::string id = expect_post_names_the_damage(root + "/ref", out, fault, post_toml);
    const auto rep =
        run_dicamp("report '" + out + "' -o '" + out + "/r.html' --config '" + post_toml + "'");
    EXPECT_EQ(rep.exit_code, 1) << rep.out << rep.err;
    EXPECT_NE(rep.err.find(id), std::string::npos) << rep.err;
    EXPECT_FALSE(fs::exists(out + "/r.html"));
    // --allow-missing: the rest is used, the exclusion and its weight share are stated.
    const auto a = run_dicamp("post '" + out + "' --config '" + post_toml + "' --allow-missing");
    EXPECT_EQ(a.exit_code, 0) << a.out << a.err;
    EXPECT_NE(a.err.find(id), std::string::npos) << a.err;
    EXPECT_NE(a.err.find("weight share"), std::string::npos) << a.err;
    EXPECT_NE(slurp(out + "/post/MANIFEST").find("cases_excluded = 1"), std::string::npos);
    EXPECT_NE(tables(out + "/post"), ref_tables)
        << "one case fewer must change the tables (and say so)";
    const auto ar = run_dicamp("report '" + out + "' -o '" + out + "/r.html' --config '" +
                               post_toml + "' --allow-missing");
    EXPECT_EQ(ar.exit_code, 0) << ar.err;
    EXPECT_NE(slurp(out + "/r.html").find("Damaged or missing results"), std::string::npos);
  }
}

// A folder without its store (cases/ copied on its own): no store checksum to check against, so
// each file's seal is checked before libhdf5 reads any of it (libhdf5 1.10 is not safe on
// damaged files: see the result_h5 fuzz regression). The same faults are named and exit 1;
// with --allow-missing the excluded weight share is stated as unknown (the weights are in the
// files that cannot be read).
TEST(PostReliability, DamagedResultsWithoutAStoreAreNamedNeverRead) {
  const std::string root = scratch_dir("post_damaged_storeless");
  const std::string cfg = copy_configs(root);
  const std::string post_toml = cfg + "/post_quickstart.toml";
  copy_of_quickstart_run(root + "/run");
  fs::create_directories(root + "/ref");
  fs::copy(root + "/run/cases", root + "/ref/cases", fs::copy_options::recursive);
  ASSERT_EQ(run_dicamp("post '" + root + "/ref' --config '" + post_toml + "'").exit_code, 0);
  const auto ref_tables = tables(root + "/ref/post");
  std::vector<Fault> faults = damaged_bytes();
  faults.push_back({"last byte dropped",
                    [](const std::string& f) { fs::resize_file(f, fs::file_size(f) - 1); }});
  int n = 0;
  for (const Fault& fault : faults) {
    SCOPED_TRACE(fault.name);
    const std::string out = root + "/f" + std::to_string(n++);
    expect_post_names_the_damage(root + "/ref", out, fault, post_toml);
    const auto a = run_dicamp("post '" + out + "' --config '" + post_toml + "' --allow-missing");
    EXPECT_EQ(a.exit_code, 0) << a.out << a.err;
    EXPECT_NE(a.err.find("weight share unknown"), std::string::npos) << a.err;
    EXPECT_NE(slurp(out + "/post/MANIFEST").find("weight_read_share = \"unknown\""),
              std::string::npos);
    EXPECT_NE(tables(out + "/post"), ref_tables)
        << "one case fewer must change the tables (and say so)";
  }
}

// Without a store, one case in two files (an older dicamp's flat cases/<id>.h5 beside
// cases/<ab>/<id>.h5) would count twice: refused, naming both files, nothing written.
TEST(PostReliability, OneCaseInTwoFilesWithoutAStoreIsRefused) {
  const std::string root = scratch_dir("post_two_files");
  const std::string cfg = copy_configs(root);
  copy_of_quickstart_run(root + "/run");
  fs::create_directories(root + "/f");
  fs::copy(root + "/run/cases", root + "/f/cases", fs::copy_options::recursive);
  const std::string victim = first_result(root + "/f");
  const std::string flat = root + "/f/cases/" + fs::path(victim).filename().string();
  fs::copy_file(victim, flat);
  const auto p = run_dicamp("post '" + root + "/f' --config '" + cfg + "/post_quickstart.toml'");
  EXPECT_EQ(p.exit_code, 2) << p.out << p.err;
  EXPECT_NE(p.err.find("has two result files"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find(flat), std::string::npos) << p.err;
  EXPECT_FALSE(fs::exists(root + "/f/post"));
}

// Weights, exposure and design life follow the campaign file as it now stands: after editing an
// axis probability, the design life, the cycles per year and a phase time, `dicamp run` runs
// nothing and post equals, bit for bit, a fresh run of the edited campaign.
TEST(PostReliability, WeightsFollowTheEditedCampaign) {
  const std::string root = scratch_dir("post_weights");
  const std::string cfg = copy_configs(root);
  const std::string post_toml = cfg + "/post_quickstart.toml";
  run_quickstart(cfg, root + "/old");
  std::string text = slurp(cfg + "/quickstart.toml");
  text = replaced(text, "p = [0.6, 0.4]", "p = [0.5, 0.5]");
  text = replaced(text, "design_life_cycles = 12000.0", "design_life_cycles = 9000.0");
  text = replaced(text, "cycles_per_year = 480.0", "cycles_per_year = 600.0");
  text = replaced(text, "time_s = 300.0", "time_s = 200.0");
  write_text(cfg + "/quickstart.toml", text);
  const auto rerun = run_dicamp("run '" + cfg + "/quickstart.toml' --out '" + root + "/old'");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.out.find("0 to run"), std::string::npos) << rerun.out;
  ASSERT_EQ(run_dicamp("post '" + root + "/old' --config '" + post_toml + "'").exit_code, 0);
  run_quickstart(cfg, root + "/fresh");
  ASSERT_EQ(run_dicamp("post '" + root + "/fresh' --config '" + post_toml + "'").exit_code, 0);
  const auto a = tables(root + "/old/post"), b = tables(root + "/fresh/post");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : b) EXPECT_EQ(a.count(name) ? a.at(name) : "", bytes) << name;
}

// A result whose case the campaign no longer has is ignored and counted.
TEST(PostReliability, ResultsNoLongerInTheCampaignAreIgnoredAndCounted) {
  const std::string root = scratch_dir("post_retired");
  const std::string cfg = copy_configs(root);
  copy_of_quickstart_run(root + "/out");
  // A third speed level: new cases (not run: pending), none retired; then drop one of the old
  // levels: its cases' results stay in the folder, outside the campaign.
  const std::string text = slurp(cfg + "/quickstart.toml");
  const auto pos = text.find("name = \"speed\"");
  ASSERT_NE(pos, std::string::npos);
  const auto vpos = text.find("values = [", pos), ppos = text.find("p = [", pos);
  std::string edited = text;
  const std::string values = text.substr(vpos, text.find('\n', vpos) - vpos);
  const std::string probs = text.substr(ppos, text.find('\n', ppos) - ppos);
  edited.replace(ppos, probs.size(), "p = [1.0]");
  edited.replace(vpos, values.size(), values.substr(0, values.find(',')) + "]");
  write_text(cfg + "/quickstart.toml", edited);
  const auto p = run_dicamp("post '" + root + "/out' --config '" + cfg +
                            "/post_quickstart.toml' --campaign '" + cfg + "/quickstart.toml'");
  ASSERT_EQ(p.exit_code, 0) << p.out << p.err;
  EXPECT_NE(p.out.find("24 results no longer in the campaign ignored"), std::string::npos) << p.out;
  EXPECT_NE(slurp(root + "/out/post/MANIFEST").find("results_not_in_campaign = 24"),
            std::string::npos);
}

// post killed (SIGKILL, injected through DICAMP_POST_KILL_AT) at every step of writing its set,
// each output and the final swap: the post folder always holds the old complete set or the new
// complete set, never a mixture; leftovers of killed runs are cleared by the next post. With
// `two_steps` (DICAMP_POST_NO_EXCHANGE: file systems without RENAME_EXCHANGE) a kill between
// its two renames may also leave no set.
static void expect_old_or_new_set_after_kills(bool two_steps) {
  const std::string root = scratch_dir(two_steps ? "post_kill_two_steps" : "post_kill");
  const std::string cfg = copy_configs(root);
  copy_of_quickstart_run(root + "/out");
  const std::string old_toml = cfg + "/post_quickstart.toml", new_toml = cfg + "/post_new.toml";
  write_text(new_toml, replaced(slurp(old_toml), "worst_cases = 5", "worst_cases = 3"));
  ASSERT_EQ(run_dicamp("post '" + root + "/out' --config '" + old_toml + "'").exit_code, 0);
  const auto old_set = snapshot(root + "/out/post");
  // The new set, made once in a copy of the folder.
  fs::copy(root + "/out", root + "/copy", fs::copy_options::recursive);
  ASSERT_EQ(run_dicamp("post '" + root + "/copy' --config '" + new_toml + "'").exit_code, 0);
  const auto new_tables = tables(root + "/copy/post");
  ASSERT_NE(tables(root + "/out/post"), new_tables);
  int kills = 0;
  for (int at = 1; at < 100; ++at) {
    const std::string cmd = "cd '" + std::string(DICAMP_TEST_TMP) + "' && " +
                            (two_steps ? "DICAMP_POST_NO_EXCHANGE=1 " : "") +
                            "DICAMP_POST_KILL_AT=" + std::to_string(at) + " '" +
                            std::string(DICAMP_EXE) + "' post '" + root + "/out' --config '" +
                            new_toml + "' >/dev/null 2>&1";
    // Restore the old set first, then kill the new post at step `at`.
    fs::remove_all(root + "/out/post");
    fs::create_directories(root + "/out/post");
    for (const auto& [name, bytes] : old_set) {
      std::ofstream(root + "/out/post/" + name, std::ios::binary) << bytes;
    }
    const int status = std::system(cmd.c_str());
    const bool killed =
        WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + 9);
    const auto now = snapshot(root + "/out/post");
    if (now != old_set && !(two_steps && now.empty())) {
      EXPECT_EQ(tables(root + "/out/post"), new_tables) << "kill at step " << at << ": a mixture";
    }
    if (!killed) {
      EXPECT_EQ(tables(root + "/out/post"), new_tables);
      break;
    }
    ++kills;
  }
  EXPECT_GE(kills, 10) << "the kill points must cover every output and the swap";
  // The next post clears what the killed ones left beside the set.
  ASSERT_EQ(run_dicamp("post '" + root + "/out' --config '" + new_toml + "'").exit_code, 0);
  for (const auto& e : fs::directory_iterator(root + "/out"))
    EXPECT_EQ(e.path().filename().string().rfind(".post-", 0), std::string::npos) << e.path();
}

TEST(PostReliability, KilledPostLeavesTheOldOrTheNewSet) {
  expect_old_or_new_set_after_kills(false);
}

TEST(PostReliability, KilledPostWithoutRenameExchangeLeavesTheOldTheNewOrNoSet) {
  expect_old_or_new_set_after_kills(true);
}

// A campaign folder on read-only media: status, post --out elsewhere and report -o elsewhere
// work, and nothing inside the folder is created or changed. A read-only bind mount in a
// private mount namespace of a child (permission bits do not stop root).
TEST(PostReliability, ReadOnlyCampaignFolder) {
  const std::string root = scratch_dir("post_readonly");
  const std::string cfg = copy_configs(root);
  copy_of_quickstart_run(root + "/out");
  const std::string out = root + "/out";
  const auto before = snapshot(out);
  const std::string script =
      "set -e; mount --bind '" + out + "' '" + out + "'; mount -o remount,bind,ro '" + out +
      "'; "
      "touch '" +
      out +
      "/probe' 2>/dev/null && exit 77; "
      "'" +
      std::string(DICAMP_EXE) + "' status '" + out + "' > '" + root +
      "/status.txt'; "
      "'" +
      std::string(DICAMP_EXE) + "' post '" + out + "' --config '" + cfg +
      "/post_quickstart.toml' --out '" + root + "/elsewhere' > '" + root +
      "/post.txt'; "
      "'" +
      std::string(DICAMP_EXE) + "' report '" + out + "' --config '" + cfg +
      "/post_quickstart.toml' -o '" + root + "/report.html' > '" + root + "/report.txt'";
  const std::string cmd = "unshare -m sh -c \"" +
                          std::regex_replace(script, std::regex("\""), "\\\"") + "\" 2>'" + root +
                          "/err.txt'";
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0 && (slurp(root + "/err.txt").find("mount") != std::string::npos ||
                    slurp(root + "/err.txt").find("unshare") != std::string::npos || code == 77))
    GTEST_SKIP() << "no read-only bind mount here: " << slurp(root + "/err.txt");
  ASSERT_EQ(code, 0) << slurp(root + "/err.txt");
  EXPECT_NE(slurp(root + "/status.txt").find("48 done"), std::string::npos)
      << slurp(root + "/status.txt");
  EXPECT_TRUE(fs::exists(root + "/elsewhere/post/damage.csv"));
  EXPECT_TRUE(fs::exists(root + "/report.html"));
  EXPECT_EQ(snapshot(out), before) << "nothing may be written inside a read-only campaign folder";
  // And the store without its WAL is opened immutable in-process too.
  dicamp::campaign::CampaignStore ro(out, dicamp::campaign::StoreAccess::read_only);
  EXPECT_EQ(ro.counts().done, 48);
}

// The ten post.toml mistakes of the issue: each exit 2 naming file:line: key, nothing written.
TEST(PostReliability, PostTomlMistakesAreBadInput) {
  const std::string root = scratch_dir("post_toml_mistakes");
  const std::string cfg = copy_configs(root);
  copy_of_quickstart_run(root + "/out");
  const std::string base = slurp(cfg + "/post_quickstart.toml");
  const std::string polar =
      "\n[[polar]]\nname = \"twin\"\nchannel = \"gear.main_left.oleo.force\"\n";
  const std::string envelope = "\n[[envelope]]\nname = \"twin_env\"\nevent = \"first_slide\"\n";
  const std::string spectrum =
      "\n[[spectrum]]\nchannel = \"gear.main_left.oleo.force\"\n"
      "range_bins = { lo = 0.0, hi = 1.0e5, n = 10 }\nmean_bins = { lo = 0.0, hi = 1.0e5, n = 10 "
      "}\n";
  auto polar_named = [](const std::string& name) {
    return "\n[[polar]]\nname = \"" + name + "\"\nchannel = \"gear.main_left.oleo.force\"\n";
  };
  auto polar_step = [](const std::string& step) {
    return "\n[[polar]]\nname = \"fine\"\nchannel = "
           "\"gear.main_left.oleo.force\"\nheading_step_deg = " +
           step + "\n";
  };
  struct Mistake {
    std::string name, extra, key;
  };
  const Mistake mistakes[] = {
      {"two polars of one name", polar + polar, "polar[3].name"},
      {"two envelopes of one name", envelope + envelope, "envelope[3].name"},
      {"two spectra of one channel", spectrum, "spectrum[2].channel"},
      {"a polar named .", polar_named("."), "polar[2].name"},
      {"a polar named NUL", polar_named("\\u0000"), "polar[2].name"},
      {"polars a/b and a_b", polar_named("a_b") + polar_named("a/b"), "polar[3].name"},
      {"a 300-character name", polar_named(std::string(300, 'x')), "polar[2].name"},
      {"heading step 1e-5", polar_step("1e-5"), "polar[2].heading_step_deg"},
      {"heading step 1e-300", polar_step("1e-300"), "polar[2].heading_step_deg"},
      {"1e10 cells",
       "\n[[spectrum]]\nchannel = \"other\"\nrange_bins = { lo = 0.0, hi = 1.0, n = 100000 }\n"
       "mean_bins = { lo = 0.0, hi = 1.0, n = 100000 }\n",
       "range_bins"},
  };
  const auto before = snapshot(root + "/out");
  int n = 0;
  for (const Mistake& m : mistakes) {
    SCOPED_TRACE(m.name);
    const std::string file = root + "/mistake" + std::to_string(n++) + ".toml";
    write_text(file, base + m.extra);
    const auto r = run_dicamp("post '" + root + "/out' --config '" + file + "'");
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(file + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(m.key), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(root + "/out"), before) << "nothing may be written";
  }
}
