// Helpers for the campaign system tests: small campaign files and bitwise comparison of the
// result datasets of two output folders (attributes and the /run group are run facts, not
// results, and are not compared).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "campaign/io/h5_io.hpp"
#include "tests/system/cli_runner.hpp"

namespace dicamp::test {

inline std::string source_path(const std::string& rel) {
  return std::string(DICAMP_SOURCE_DIR) + "/" + rel;
}

// A campaign of nh x ns very short cases (heading x speed), each level equally likely.
inline std::string tiny_campaign(const std::string& name, int nh, int ns, double duration_s = 1.0,
                                 const std::string& extra = "") {
  std::string h, hp, s, sp;
  for (int i = 0; i < nh; ++i) {
    h.append(i ? ", " : "")
        .append(std::to_string(i * 10));  // append: GCC 12 -Wrestrict false positive on operator+
    hp += (i ? ", " : "") + std::string("1.0");
  }
  for (int i = 0; i < ns; ++i) {
    s.append(i ? ", " : "").append(std::to_string(i * 2));
    sp += (i ? ", " : "") + std::string("1.0");
  }
  auto probs = [](int n) {
    std::string out;
    for (int i = 0; i < n; ++i) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", 1.0 / n);
      out += buf;
    }
    return out;
  };
  return "[campaign]\nname = \"" + name +
         "\"\nseed = 7\nfatigue_channels = \"gear.*.oleo.force\"\n"
         "timeseries_channels = \"gear.nose.oleo.force\"\n"
         "[template.case]\naircraft = \"" +
         source_path("configs/aircraft/helo_10t.toml") + "\"\nship = \"" +
         source_path("configs/ships/frigate_3200t.toml") +
         "\"\nduration_s = " + std::to_string(duration_s) +
         "\nramp_s = 3.0\noutput_rate_hz = 10.0\n"
         "[template.motion]\nkind = \"seaway\"\nsea_state = \"5\"\nheading_deg = 0.0\ncomponents = "
         "10\n"
         // Still air and a 3 s ramp-in: SS5 faded in over half a second throws the aircraft off
         // its wheels (lateral deck accelerations of ~2 g), and these tests are about the engine.
         "[template.wind]\nspeed_kn = 0.0\n"
         "[[axis]]\nname = \"heading\"\nkey = \"motion.heading_deg\"\nvalues = [" +
         h + "]\np = [" + probs(nh) +
         "]\n[[axis]]\nname = \"speed\"\nkey = \"motion.speed_kn\"\nvalues = [" + s + "]\np = [" +
         probs(ns) + "]\n" + extra;
}

using Datasets = std::map<std::string, std::vector<unsigned char>>;

// Every dataset of a result file, as raw bytes (doubles, int64s or joined strings).
inline Datasets read_datasets(const std::string& file) {
  Datasets out;
  campaign::H5Reader r(file);
  for (const std::string g :
       {"/inputs", "/summary", "/events", "/limits", "/turning_points", "/timeseries"}) {
    if (!r.exists(g)) continue;
    for (const auto& name : r.list(g)) {
      const std::string p = g + "/" + name;
      std::vector<unsigned char> bytes;
      try {
        const auto v = r.read_doubles(p);
        bytes.resize(v.size() * sizeof(double));
        if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
      } catch (const std::exception&) {
        for (const auto& s : r.read_strings(p)) {
          bytes.insert(bytes.end(), s.begin(), s.end());
          bytes.push_back(0);
        }
      }
      out[p] = std::move(bytes);
    }
  }
  return out;
}

// `mpirun [options] -np N <ranks>` with its output in `log`; its exit status (std::system's).
// OpenMPI's own components leak at exit (dlopen'ed, "unknown module" to LeakSanitizer): under
// the sanitizer preset, leak checking is switched off for the ranks alone (-x exports it).
inline int run_mpirun(int np, const std::string& options, const std::string& ranks,
                      const std::string& log) {
  const std::string cmd =
      "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe " + options +
      " -x ASAN_OPTIONS -np " + std::to_string(np) + " " + ranks + " > '" + log + "' 2>&1";
  return std::system(cmd.c_str());
}

// Why an MPI test cannot run here ("" when it can): no mpirun, or it failed to start (ORTE).
inline std::string mpirun_unavailable() {
  return std::system("command -v mpirun >/dev/null 2>&1") != 0 ? "mpirun not installed" : "";
}
inline std::string mpirun_unavailable(int rc, const std::string& log) {
  return rc != 0 && log.find("ORTE") != std::string::npos ? "mpirun cannot start here: " + log : "";
}

// The result files of a campaign folder, relative to its cases/ ("ab/<id>.h5").
inline std::vector<std::string> result_files(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/cases"))
    if (e.is_regular_file())
      names.push_back(std::filesystem::relative(e.path(), dir + "/cases").string());
  std::sort(names.begin(), names.end());
  return names;
}

// Expects both folders to hold the same case files with bitwise-identical datasets.
inline void expect_same_results(const std::string& a, const std::string& b) {
  const auto fa = result_files(a), fb = result_files(b);
  ASSERT_EQ(fa, fb);
  ASSERT_FALSE(fa.empty());
  for (const auto& f : fa) {
    const Datasets da = read_datasets(a + "/cases/" + f), db = read_datasets(b + "/cases/" + f);
    ASSERT_EQ(da.size(), db.size()) << f;
    for (const auto& [k, v] : da) {
      ASSERT_TRUE(db.count(k)) << f << ": " << k;
      EXPECT_TRUE(v == db.at(k)) << f << ": " << k << " differs";
    }
  }
}

}  // namespace dicamp::test
