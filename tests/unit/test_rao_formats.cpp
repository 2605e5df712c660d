// RAO files as users have them (campaign/config/rao_formats.hpp): WAMIT .4 and Capytaine netCDF-4
// read to the same RAOs as the equivalent dicamp CSV. The three fixtures in
// tests/data/rao_formats/ come from one hand example (make_fixtures.py there documents it and
// converts it by hand, independently of the reader). Tolerance 1e-9 relative: the fixtures
// carry 16-17 significant digits, so only round-off of the conversions remains.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/config/rao_formats.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/io/motion_io.hpp"
#include "core/error.hpp"
#include "core/rao.hpp"
#include "core/types.hpp"
#include "tests/support/input_error.hpp"

namespace fs = std::filesystem;
using dicamp::InputError;
using namespace dicamp;
using namespace dicamp::campaign;

namespace {

const std::string kDir = std::string(DICAMP_SOURCE_DIR) + "/tests/data/rao_formats/";
const std::string kCsv = kDir + "hand_example.csv";
const std::string kWamit = kDir + "hand_example.4";
const std::string kNc = kDir + "hand_example.nc";
constexpr double kUlen = 100.0;  // the ULEN make_fixtures.py used

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "rao_formats";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = scratch(name);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Field `field` (0-based, blank-separated) of a .4 line replaced by `value`.
std::string with_field(const std::string& line, int field, const std::string& value) {
  std::istringstream is(line);
  std::vector<std::string> f;
  for (std::string w; is >> w;) f.push_back(w);
  f.at(field) = value;
  std::string out;
  for (const auto& w : f) out += (out.empty() ? "" : " ") + w;
  return out;
}

using dicamp::test::input_error;

void expect_same_raos(const core::RaoTable& ref, const core::RaoTable& got) {
  ASSERT_EQ(got.omega.size(), ref.omega.size());
  ASSERT_EQ(got.heading.size(), ref.heading.size());
  EXPECT_EQ(got.starboard_only, ref.starboard_only);
  for (double w : ref.omega) {
    for (double h : ref.heading) {
      const core::Rao6 a = core::interpolate(ref, w, h, 0.0);
      const core::Rao6 b = core::interpolate(got, w, h, 0.0);
      for (int d = 0; d < 6; ++d)
        EXPECT_LE(std::abs(a[d] - b[d]), 1e-9 * std::abs(a[d]))
            << core::kDofNames[d] << " at omega " << w << ", heading " << core::rad2deg(h) << ": "
            << a[d] << " vs " << b[d];
    }
  }
}

}  // namespace

TEST(RaoFormats, WamitFixtureReadsToTheCsvRaos) {
  expect_same_raos(read_rao_csv(kCsv), read_wamit_rao4(kWamit, {kUlen, 0.0}));
}

TEST(RaoFormats, CapytaineFixtureReadsToTheCsvRaos) {
  expect_same_raos(read_rao_csv(kCsv), read_capytaine_netcdf(kNc, {"RAO", 0.0}));
}

TEST(RaoFormats, ReadRaoFileDispatchesOnTheExtension) {
  const core::RaoTable ref = read_rao_csv(kCsv);
  RaoFileOptions opt;
  opt.wamit_ulen_m = kUlen;
  expect_same_raos(ref, read_rao_file(kCsv, opt));
  expect_same_raos(ref, read_rao_file(kWamit, opt));
  expect_same_raos(ref, read_rao_file(kNc, opt));
  const std::string txt = write_text("raos.txt", "1 2 3\n");
  const std::string msg = input_error([&] { read_rao_file(txt, opt); });
  EXPECT_NE(msg.find("raos.txt: unknown RAO file extension '.txt': valid are .csv, .4, .nc"),
            std::string::npos)
      << msg;
}

// Hand example of the heading and axis conversion, one line per mode (values in WAMIT's
// non-dimensional form, ULEN = 50 m). BETA = 135 deg: the waves travel along
// (cos 135, sin 135) = (-0.71, +0.71) in WAMIT's axes, i.e. aft and to port, so they come from
// ahead and from starboard: dicamp heading 45 deg = 180 - 135.
TEST(RaoFormats, WamitHandExampleHeadingAndSigns) {
  const std::string path = write_text("hand.4",
                                      " 10.0 135.0 1 1.0 0.0 1.0 0.0\n"
                                      " 10.0 135.0 2 2.0 90.0 0.0 2.0\n"
                                      " 10.0 135.0 3 1.0 0.0 1.0 0.0\n"
                                      " 10.0 135.0 4 5.0 0.0 5.0 0.0\n"
                                      " 10.0 135.0 5 5.0 -90.0 0.0 -5.0\n"
                                      " 10.0 135.0 6 1.0 180.0 -1.0 0.0\n");
  const core::RaoTable t = read_wamit_rao4(path, {50.0, 12.0});
  ASSERT_EQ(t.heading.size(), 1u);
  EXPECT_NEAR(core::rad2deg(t.heading[0]), 45.0, 1e-12);
  EXPECT_NEAR(t.omega[0], core::kTwoPi / 10.0, 1e-15);
  EXPECT_NEAR(core::ms2knots(t.speed[0]), 12.0, 1e-12);
  EXPECT_TRUE(t.starboard_only);
  using C = core::Complex;
  const C expected[6] = {
      {1.0, 0.0},   // surge unchanged
      {0.0, -2.0},  // sway: y port -> starboard, negated
      {-1.0, 0.0},  // heave: z up -> down, WAMIT's 1 at 0 deg is dicamp's 1 at 180 deg
      {0.1, 0.0},   // roll: 5 per A/ULEN = 5 / 50 rad/m, sign kept
      {0.0, 0.1},   // pitch: WAMIT's bow-down positive -> dicamp's bow-up, negated
      {0.02, 0.0},  // yaw: WAMIT's bow-to-port positive -> bow to starboard, negated
  };
  for (int d = 0; d < 6; ++d)
    EXPECT_LE(std::abs(t.at(0, 0, 0, d) - expected[d]), 1e-15) << core::kDofNames[d];
}

TEST(RaoFormats, WamitHeadingsCoverBothSidesGiveAFullCircleTable) {
  std::string text;
  for (const char* beta : {"180.0", "90.0", "0.0", "-90.0"})
    for (int i = 1; i <= 6; ++i)
      text += std::string("8.0 ") + beta + " " + std::to_string(i) + " 1.0 0.0 1.0 0.0\n";
  const core::RaoTable t = read_wamit_rao4(write_text("circle.4", text), {1.0, 0.0});
  ASSERT_EQ(t.heading.size(), 4u);
  const double expected_deg[] = {0.0, 90.0, 180.0, 270.0};  // 180 - beta, wrapped to [0, 360)
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(core::rad2deg(t.heading[i]), expected_deg[i], 1e-12);
  EXPECT_FALSE(t.starboard_only);
  // 180 and -180 are the same direction: refused rather than silently picking one.
  std::string dup;
  for (const char* beta : {"180.0", "-180.0"})
    for (int i = 1; i <= 6; ++i)
      dup += std::string("8.0 ") + beta + " " + std::to_string(i) + " 1.0 0.0 1.0 0.0\n";
  const std::string dup_path = write_text("dup.4", dup);
  const std::string msg = input_error([&] { read_wamit_rao4(dup_path, {1.0, 0.0}); });
  EXPECT_NE(msg.find("are the same wave heading"), std::string::npos) << msg;
}

// Line 13 of the fixture is its first wave line (12 skipped limit lines come first).
TEST(RaoFormats, WamitBadFilesNameFileAndLine) {
  auto lines = lines_of(kWamit);
  ASSERT_GT(lines.size(), 20u);
  struct Case {
    std::string name, text, expect;
  };
  std::vector<Case> cases;
  {
    auto l = lines;
    l[12] = with_field(l[12], 2, "7");
    cases.push_back({"mode7.4", joined(l), "mode7.4:13: field 3 (I) = 7: mode must be 1..6"});
  }
  {
    auto l = lines;
    l[14] = with_field(l[14], 5, "abc");
    cases.push_back({"text.4", joined(l), "text.4:15: field 6 (Re) = 'abc': not a finite number"});
  }
  {
    auto l = lines;
    l.back() = l.back().substr(0, l.back().size() / 2);  // cut mid-line, as a full disk does
    cases.push_back({"cut.4", joined(l), "cut.4:" + std::to_string(l.size()) + ": "});
  }
  {
    auto l = lines;
    l.pop_back();  // truncated at a line end: the last heading misses its yaw line
    const int group_start = static_cast<int>(lines.size()) - 5;
    cases.push_back({"short.4", joined(l),
                     "short.4:" + std::to_string(group_start) +
                         ": PER = 5 s, BETA = 30 deg has "
                         "no line for mode(s) 6"});
  }
  {
    auto l = lines;
    l[12] = with_field(l[12], 3, "9.5");  // Mod no longer matches Re/Im: columns not as labelled
    cases.push_back({"mislabel.4", joined(l), "mislabel.4:13: Mod = 9.5"});
  }
  {
    auto l = lines;
    l.erase(l.begin() + 12, l.begin() + 18);  // one (period, beta) missing entirely
    cases.push_back({"hole.4", joined(l), "no lines for PER = 12 s, BETA = 90 deg"});
  }
  for (const auto& c : cases) {
    const std::string path = write_text(c.name, c.text);
    const std::string msg = input_error([&] { read_wamit_rao4(path, {kUlen, 0.0}); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
  }
}

TEST(RaoFormats, WamitNeedsUlen) {
  const std::string msg = input_error([] { read_wamit_rao4(kWamit, {0.0, 0.0}); });
  EXPECT_NE(msg.find("ULEN = 0 m"), std::string::npos) << msg;
  RaoFileOptions opt;  // read_rao_file without a length: the same error, not a silent default
  EXPECT_NE(input_error([&] { read_rao_file(kWamit, opt); }).find("ULEN"), std::string::npos);
}

TEST(RaoFormats, CapytaineBadFilesNameFileAndVariable) {
  struct Case {
    std::string variable, expect;
  };
  const std::vector<Case> cases = {
      {"response", "hand_example.nc: variable 'response': not found in the file (variables: "},
      {"RAO_no_complex", "variable 'RAO_no_complex': dimension 'complex' missing"},
      {"RAO_int", "variable 'RAO_int': must be a floating-point array"},
  };
  for (const auto& c : cases) {
    const std::string msg = input_error([&] { read_capytaine_netcdf(kNc, {c.variable, 0.0}); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
}

TEST(RaoFormats, CapytaineTruncatedFileIsAnInputError) {
  std::ifstream in(kNc, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::size_t keep : {bytes.size() / 2, std::size_t{100}}) {
    const std::string path =
        write_text("cut_" + std::to_string(keep) + ".nc", bytes.substr(0, keep));
    const std::string msg = input_error([&] { read_capytaine_netcdf(path, {"RAO", 0.0}); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
  }
  const std::string text = write_text("text.nc", "netcdf x { }\n");
  EXPECT_NE(input_error([&] {
              read_capytaine_netcdf(text, {"RAO", 0.0});
            }).find("not a netCDF-4"),
            std::string::npos);
}

// A ship file names a .4 or .nc table with the keys the readers need (rao_length_m for WAMIT's
// ULEN, rao_variable for Capytaine): it loads to the CSV's RAOs; without ULEN it is bad input
// naming the ship file.
TEST(RaoFormats, ShipFileTakesWamitAndCapytaineTables) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "rao_formats_ship";
  fs::create_directories(dir);
  const std::string data = std::string(DICAMP_SOURCE_DIR) + "/tests/data/rao_formats/";
  auto ship_with = [&](const std::string& name, const std::string& extra) {
    const fs::path p = dir / (name + ".toml");
    std::ofstream(p) << "[ship]\nname = \"t\"\n[hull]\nlength_m = 109.0\nbeam_m = 14.8\n"
                        "draught_m = 4.1\nblock_coefficient = 0.472\ngm_m = 1.1\n"
                     << extra << "\n";
    return p.string();
  };
  const core::RaoTable csv = read_rao_csv(data + "hand_example.csv");
  for (const auto& [name, extra] : std::vector<std::pair<std::string, std::string>>{
           {"wamit", "rao_file = \"" + data + "hand_example.4\"\nrao_length_m = 100.0"},
           {"capytaine", "rao_file = \"" + data + "hand_example.nc\""}}) {
    const core::ShipModel s = load_ship_config(ship_with(name, extra));
    ASSERT_TRUE(s.rao) << name;
    for (double w : csv.omega)
      for (double h : csv.heading) {
        const core::Rao6 a = core::interpolate(csv, w, h, 0.0),
                         b = core::interpolate(*s.rao, w, h, 0.0);
        for (int d = 0; d < 6; ++d)
          EXPECT_NEAR(std::abs(a[d] - b[d]), 0.0, 1e-9 * (std::abs(a[d]) + 1e-12)) << name;
      }
  }
  const std::string bad = ship_with("no_ulen", "rao_file = \"" + data + "hand_example.4\"");
  try {
    load_ship_config(bad);
    FAIL() << "no ULEN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ULEN"), std::string::npos) << e.what();
  }
}

// The keys beside rao_file come from their descriptions (RaoFileOptions), so the generated
// bounds tests would reach them, but the reference frigate has no rao_file for them to sit
// beside: their ranges are checked here, at the key's line of a ship file that has one.
TEST(RaoFormats, RaoFileOptionsOutOfRangeAreNamedAtTheirLine) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "rao_formats_options";
  fs::create_directories(dir);
  const std::string data = std::string(DICAMP_SOURCE_DIR) + "/tests/data/rao_formats/";
  for (const auto& [line, rule] : std::vector<std::pair<std::string, std::string>>{
           {"rao_length_m = 15000", "must be in [0, 10000]"},
           {"rao_speed_kn = -1", "must be in [0, 60]"}}) {
    const fs::path p = dir / "ship.toml";
    std::ofstream(p) << "[ship]\nname = \"t\"\n[hull]\nlength_m = 109.0\nbeam_m = 14.8\n"
                        "draught_m = 4.1\nblock_coefficient = 0.472\ngm_m = 1.1\n"
                        "rao_file = \""
                     << data << "hand_example.4\"\n"
                     << line << "\n";
    try {
      load_ship_config(p.string());
      FAIL() << line << " accepted";
    } catch (const InputError& e) {
      const std::string key = line.substr(0, line.find(' '));
      EXPECT_NE(std::string(e.what()).find(p.string() + ":10: hull." + key + " = "),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
    }
  }
}
