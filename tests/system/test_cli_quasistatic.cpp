// `dicamp quasistatic` end to end (a short sea-state-3 case, a static heel past turnover) and bad
// input (exit 2, the flag named, nothing written).
#include <gtest/gtest.h>

#include <filesystem>

#include "campaign/io/csv_io.hpp"
#include "cli_runner.hpp"

using dicamp::test::run_dicamp;
using dicamp::test::scratch_dir;
using dicamp::test::write_text;

namespace {
const std::string kRoot = DICAMP_SOURCE_DIR;

std::string write_case(const std::string& dir, const std::string& motion) {
  const std::string path = dir + "/case.toml";
  write_text(path, "[case]\nname = \"qs\"\naircraft = \"" + kRoot +
                       "/configs/aircraft/helo_10t.toml\"\n"
                       "ship = \"" +
                       kRoot +
                       "/configs/ships/frigate_3200t.toml\"\nduration_s = 5.0\n"
                       "output_rate_hz = 20.0\n[operation]\nsurface = \"wet\"\n[motion]\n" +
                       motion);
  return path;
}

const char* kSeaState3 =
    "kind = \"seaway\"\nsea_state = \"3\"\nheading_deg = 120.0\nspeed_kn = 15.0\n";
}  // namespace

TEST(CliQuasistatic, SeaState3CaseWritesTheMarginSeries) {
  const std::string d = scratch_dir("qs_ss3");
  const auto r = run_dicamp("quasistatic " + write_case(d, kSeaState3) +
                            " --wind-speed-kn 30 --wind-dir-deg 60 --lateral-area-m2 30 --out " +
                            d + "/m.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s :
       {"TOR", "PBD", "turnover (deg)", "pitchback (deg)", "slide (mu - ratio)", "mu 0.60"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const auto t = dicamp::campaign::read_numeric_csv(d + "/m.csv");
  EXPECT_EQ(t.rows.size(), 101u);  // 0..5 s at 20 Hz, both ends
  for (const char* c :
       {"time_s", "roll_deg", "pitch_deg", "turnover_margin_deg", "turnover_right_margin_deg",
        "turnover_left_margin_deg", "pitchback_margin_deg", "slide_margin", "slide_ratio",
        "normal_load_factor", "body_y_n", "level_z_n", "wind_y_n", "fmg_right_wind_n",
        "fmg_right_inertia_n", "roll_wind_deg", "roll_inertia_deg", "roll_total_deg"})
    EXPECT_GE(t.column(c), 0) << c;
  // Sea state 3 moves a 3,200 t frigate by a degree or two: far from any limit; wind from
  // starboard pushes the aircraft to port.
  const int to = t.column("turnover_margin_deg"), sl = t.column("slide_margin"),
            w = t.column("wind_y_n");
  for (const auto& row : t.rows) {
    EXPECT_GT(row[static_cast<std::size_t>(to)], 20.0);
    EXPECT_GT(row[static_cast<std::size_t>(sl)], 0.3);
    EXPECT_LT(row[static_cast<std::size_t>(w)], 0.0);
  }
  const auto h = run_dicamp("quasistatic " + write_case(d, kSeaState3) + " --duration-s 2 --out " +
                            d + "/m.h5");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_TRUE(std::filesystem::exists(d + "/m.h5"));
}

TEST(CliQuasistatic, StaticHeelPastTurnoverGivesNegativeMargins) {
  const std::string d = scratch_dir("qs_heel");
  const auto r = run_dicamp("quasistatic " + write_case(d, "kind = \"fixed\"\nroll_deg = 45.0\n") +
                            " --out " + d + "/m.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = dicamp::campaign::read_numeric_csv(d + "/m.csv");
  ASSERT_FALSE(t.rows.empty());
  EXPECT_LT(t.rows[0][static_cast<std::size_t>(t.column("turnover_right_margin_deg"))], 0.0);
  EXPECT_GT(t.rows[0][static_cast<std::size_t>(t.column("turnover_left_margin_deg"))], 0.0);
  EXPECT_NEAR(t.rows[0][static_cast<std::size_t>(t.column("slide_margin"))], 0.6 - 1.0,
              1e-9);  // wet: mu 0.6
}

TEST(CliQuasistaticBadInput, WindWithoutAreaAndBadFlags) {
  const std::string d = scratch_dir("qs_bad");
  const std::string c = write_case(d, kSeaState3);
  // The reference aircraft has an [aero] side area; zeroing it leaves the wind nothing to act on.
  const auto r = run_dicamp("quasistatic " + c + " --wind-speed-kn 30 --lateral-area-m2 0 --out " +
                            d + "/m.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--wind-speed-kn 30: needs --lateral-area-m2"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/m.csv"));
  const auto n = run_dicamp("quasistatic " + c + " --duration-s -1");
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("--duration-s -1: must be in (0, 1e+06]"), std::string::npos) << n.err;
  const auto a = run_dicamp("quasistatic " + c + " --wind-speed-kn 30 --lateral-area-m2 -4");
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("--lateral-area-m2 -4: must be in [0, 10000]"), std::string::npos) << a.err;
  EXPECT_EQ(run_dicamp("quasistatic").exit_code, 2);
}
