// Every numeric key of the reference aircraft, ship and case files (configs/*/): each number in
// turn replaced by a value below and above every physical range (-1e308, 1e308), NaN and +-inf,
// and the file loaded in-process (campaign/config/physical_ranges.hpp, issue 18). Each must be an
// InputError "<file>:<line>: <dotted key>..." naming the mutated line and key, within a second.
// The CLI is sampled in tests/system/test_input_bounds.cpp.
#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/motion_io.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/post/post.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream f(path);
  for (const auto& l : lines) f << l << "\n";
}

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E' ||
         c == '_';
}

// One number in a file: line (0-based), key, and the [begin, end) columns of its text.
struct NumberSite {
  std::size_t line;
  std::string key;
  std::size_t begin, end;
};

// `key = number` and `key = [n, n, n]` lines (the value part before any comment).
std::vector<NumberSite> numbers_in(const std::vector<std::string>& lines) {
  std::vector<NumberSite> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const auto eq = l.find('=');
    if (eq == std::string::npos || l.find('#') < eq || l.find('[') < eq) continue;
    std::string key = l.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    if (key.empty() || key.find('"') != std::string::npos) continue;
    const std::size_t value_end = std::min(l.find('#', eq), l.size());
    std::size_t p = eq + 1;
    while (p < value_end && (l[p] == ' ' || l[p] == '[')) ++p;
    if (p >= value_end || !(std::isdigit(static_cast<unsigned char>(l[p])) || l[p] == '-' ||
                            l[p] == '+' || l[p] == '.'))
      continue;
    // Every number of the value (one, or the elements of an array).
    while (p < value_end) {
      while (p < value_end && !(std::isdigit(static_cast<unsigned char>(l[p])) || l[p] == '-' ||
                                l[p] == '+' || l[p] == '.'))
        ++p;
      if (p >= value_end) break;
      std::size_t q = p;
      while (q < value_end && is_number_char(l[q])) ++q;
      out.push_back({i, key, p, q});
      p = q;
    }
  }
  return out;
}

struct Mutation {
  const char* text;
  const char* what;
};
constexpr Mutation kMutations[] = {{"-1e308", "below every lower bound"},
                                   {"1e308", "above every upper bound"},
                                   {"nan", "NaN"},
                                   {"inf", "+inf"},
                                   {"-inf", "-inf"}};

// Loads every mutation of every number of `source` (written to `dir`) with `load`, and checks the
// error; `prepare` may rewrite lines of the copy first (absolute paths in case files).
void check_every_number(const std::string& source, const std::string& name,
                        const std::function<void(const std::string&)>& load,
                        const std::function<void(std::vector<std::string>&)>& prepare = {}) {
  const std::string dir = std::string(DICAMP_TEST_TMP) + "/ranges_" + name;
  fs::create_directories(dir);
  std::vector<std::string> base = lines_of(source);
  if (prepare) prepare(base);
  const std::string path = dir + "/" + fs::path(source).filename().string();
  // The file itself loads.
  write_lines(path, base);
  ASSERT_NO_THROW(load(path)) << source;
  const auto sites = numbers_in(base);
  ASSERT_GT(sites.size(), 5u) << source;
  int checked = 0;
  for (const NumberSite& s : sites) {
    for (const Mutation& m : kMutations) {
      std::vector<std::string> lines = base;
      const std::string original = lines[s.line].substr(s.begin, s.end - s.begin);
      // A negative number stays negative: "-1e308" and "-inf" are below, "1e308" above.
      lines[s.line].replace(s.begin, s.end - s.begin, m.text);
      write_lines(path, lines);
      const std::string where = source + ":" + std::to_string(s.line + 1) + ": " + s.key + " = " +
                                original + " -> " + m.text + " (" + m.what + ")";
      // CPU time of this process, not wall time: ctest -j2 on a shared 2-core machine (and the
      // sanitizer tier) stretches wall time by whatever else runs; the second is the loader's.
      const std::clock_t t0 = std::clock();
      std::string message;
      bool threw = false;
      try {
        load(path);
      } catch (const dicamp::InputError& e) {
        threw = true;
        message = e.what();
      }
      const double s_taken = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
      EXPECT_TRUE(threw) << where << ": accepted";
      if (!threw) continue;
      const std::string prefix = path + ":" + std::to_string(s.line + 1) + ": ";
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << where << ": " << message;
      EXPECT_NE(message.find(s.key), std::string::npos) << where << ": " << message;
      EXPECT_LT(s_taken, 1.0) << where;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(sites.size() * std::size(kMutations)));
}

std::vector<std::string> files_in(const std::string& rel) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kRoot + "/" + rel))
    if (e.path().extension() == ".toml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PhysicalRanges, EveryNumberOfTheAircraftFilesIsBounded) {
  for (const auto& f : files_in("configs/aircraft"))
    check_every_number(f, "aircraft", [](const std::string& p) { (void)load_aircraft_config(p); });
}

TEST(PhysicalRanges, EveryNumberOfTheShipFilesIsBounded) {
  for (const auto& f : files_in("configs/ships"))
    check_every_number(f, "ship", [](const std::string& p) { (void)load_ship_config(p); });
}

TEST(PhysicalRanges, EveryNumberOfTheCaseFilesIsBounded) {
  for (const auto& f : files_in("configs/cases")) {
    const std::string dir = fs::path(f).parent_path().string();
    // The copy lives elsewhere: its aircraft and ship paths become absolute.
    auto absolute = [dir](std::vector<std::string>& lines) {
      for (auto& l : lines) {
        for (const char* key : {"aircraft = \"", "ship = \"", "file = \""}) {
          if (l.rfind(key, 0) != 0) continue;
          const std::size_t a = std::string(key).size();
          const std::string rel = l.substr(a, l.find('"', a) - a);
          l = std::string(key) + fs::path(dir + "/" + rel).lexically_normal().string() + "\"";
        }
      }
    };
    check_every_number(
        f, "case", [](const std::string& p) { (void)load_case_file(p); }, absolute);
  }
}

// A folder where a copy of a file of configs/ finds what it refers to (aircraft/, ships/,
// cases/ and the RAO tables, by symbolic links).
void link_configs(const std::string& dir) {
  fs::create_directories(dir);
  for (const char* sub : {"aircraft", "ships", "cases", "rao"}) {
    const fs::path from = fs::path(kRoot) / "configs" / sub;
    if (fs::exists(from) && !fs::exists(fs::path(dir) / sub))
      fs::create_directory_symlink(from, fs::path(dir) / sub);
  }
}

// Campaign files: [campaign] exposure and seed, limits, derived channels, phase times, axis
// values and probabilities, and the case template (through the case reader).
TEST(PhysicalRanges, EveryNumberOfTheCampaignFilesIsBounded) {
  for (const char* name : {"quickstart.toml", "probe_fatigue.toml", "shol_wind.toml"}) {
    const std::string f = kRoot + "/configs/" + name;
    link_configs(std::string(DICAMP_TEST_TMP) + "/ranges_campaign");
    check_every_number(f, "campaign", [](const std::string& p) { (void)plan_campaign(p); });
  }
}

// Post files: S-N curves, hotspot factors, worst-case count, bins.
TEST(PhysicalRanges, EveryNumberOfThePostFilesIsBounded) {
  for (const char* name :
       {"post_quickstart.toml", "post_probe_fatigue.toml", "post_shol_wind.toml"})
    check_every_number(kRoot + "/configs/" + name, "post",
                       [](const std::string& p) { (void)read_post_config(p); });
}

// RAO tables (CSV): every field of every row of the seed table, -1e308 and 1e308 (NaN and inf
// are the CSV reader's): each an InputError at its line and column. The mutation study found
// 1e308 amplitudes diverging the case at t = 0 (exit 1) and 1e308 phases, frequencies and
// speeds accepted.
TEST(PhysicalRanges, EveryNumberOfTheRaoTableIsBounded) {
  const std::string source = kRoot + "/tests/fuzz/seeds/rao_csv/frigate_3200t.csv";
  const std::string dir = std::string(DICAMP_TEST_TMP) + "/ranges_rao";
  fs::create_directories(dir);
  const std::string path = dir + "/rao.csv";
  const std::vector<std::string> base = lines_of(source);
  write_lines(path, base);
  ASSERT_NO_THROW((void)read_rao_csv(path));
  std::size_t header = 0;
  while (base[header].empty() || base[header][0] == '#') ++header;
  std::vector<std::string> columns;
  for (std::stringstream h(base[header]); h.good();)
    columns.emplace_back(), std::getline(h, columns.back(), ',');
  int checked = 0;
  for (std::size_t i = header + 1; i < base.size(); ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      for (const char* v : {"-1e308", "1e308"}) {
        std::vector<std::string> lines = base;
        std::vector<std::string> fields;
        for (std::stringstream r(lines[i]); r.good();)
          fields.emplace_back(), std::getline(r, fields.back(), ',');
        fields.at(c) = v;
        lines[i].clear();
        for (std::size_t k = 0; k < fields.size(); ++k) lines[i] += (k ? "," : "") + fields[k];
        write_lines(path, lines);
        const std::string what = "line " + std::to_string(i + 1) + " " + columns[c] + " = " + v;
        std::string message;
        try {
          (void)read_rao_csv(path);
        } catch (const dicamp::InputError& e) {
          message = e.what();
        }
        EXPECT_FALSE(message.empty()) << what << ": accepted";
        if (message.empty()) continue;
        const std::string at =
            path + ":" + std::to_string(i + 1) + ": column '" + columns[c] + "' = ";
        EXPECT_EQ(message.rfind(at, 0), 0u) << what << ": " << message;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, static_cast<int>((base.size() - header - 1) * columns.size() * 2));
  namespace rg = dicamp::campaign::ranges;
  EXPECT_TRUE(rg::rao_rotation_deg_per_m().allows(216.0));  // the model-scale Wigley hull's pitch
  EXPECT_FALSE(rg::rao_translation_m_per_m().allows(1e308));
  EXPECT_FALSE(rg::rao_phase_deg().allows(1e308));
}

// The ranges themselves: the bound values of the issue, and the message form.
TEST(PhysicalRanges, BoundsOfTheIssue) {
  namespace rg = dicamp::campaign::ranges;
  EXPECT_TRUE(rg::mass_kg().allows(1.0));
  EXPECT_TRUE(rg::mass_kg().allows(1e5));
  EXPECT_FALSE(rg::mass_kg().allows(0.5));
  EXPECT_FALSE(rg::mass_kg().allows(1.0001e5));
  EXPECT_TRUE(rg::stiffness_n_m().allows(1e10));
  EXPECT_FALSE(rg::stiffness_n_m().allows(9.2e18));
  EXPECT_FALSE(rg::stiffness_n_m().allows(0.0));
  EXPECT_TRUE(rg::damping_n_s_m().allows(1e9));
  EXPECT_FALSE(rg::damping_n_s_m().allows(1e308));
  EXPECT_FALSE(rg::duration_s().allows(0.0));
  EXPECT_TRUE(rg::duration_s().allows(1e6));
  EXPECT_FALSE(rg::duration_s().allows(1e308));
  EXPECT_TRUE(rg::ramp_s().allows(1e4));
  EXPECT_FALSE(rg::ramp_s().allows(1e308));
  EXPECT_TRUE(rg::tire_radius_m().allows(0.05));
  EXPECT_FALSE(rg::tire_radius_m().allows(5.01));
  EXPECT_TRUE(rg::pressure_pa().allows(1e8));
  EXPECT_FALSE(rg::pressure_pa().allows(1.01e8));
  EXPECT_FALSE(rg::aircraft_coordinate_m().allows(100.5));
  EXPECT_EQ(rg::stiffness_n_m().describe(), "must be in (0, 1e+10]");
}

// Names: NUL and other control characters, '/', more than 64 characters.
TEST(NameRule, RejectsControlCharactersSlashesAndLongNames) {
  EXPECT_EQ(name_problem("main_left"), "");
  EXPECT_NE(name_problem(std::string("a\0b", 3)).find("control characters"), std::string::npos);
  EXPECT_NE(name_problem("a\tb").find("control characters"), std::string::npos);
  EXPECT_NE(name_problem("a/b").find("'/'"), std::string::npos);
  EXPECT_EQ(name_problem("a/b", 64, true), "");
  EXPECT_EQ(name_problem(std::string(64, 'x')), "");
  EXPECT_NE(name_problem(std::string(65, 'x')).find("at most 64"), std::string::npos);
  EXPECT_NE(name_problem("").find("empty"), std::string::npos);
}

}  // namespace
