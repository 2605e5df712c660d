// `dicamp seaway` end to end: outputs, statistics, determinism, measured round trip, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "cli_runner.hpp"

using dicamp::test::run_dicamp;
using dicamp::test::scratch_dir;
using dicamp::test::write_text;
namespace fs = std::filesystem;

namespace {
const std::string kShip = std::string(DICAMP_SOURCE_DIR) + "/configs/ships/frigate_3200t.toml";

std::string rao_csv(bool increasing) {
  std::string s =
      "# test RAO table\n"
      "omega_rad_s,heading_deg,surge_amp_m_per_m,surge_phase_deg,sway_amp_m_per_m,sway_phase_deg,"
      "heave_amp_m_per_m,heave_phase_deg,roll_amp_deg_per_m,roll_phase_deg,pitch_amp_deg_per_m,"
      "pitch_phase_deg,yaw_amp_deg_per_m,yaw_phase_deg\n";
  for (int h : {0, 90, 180}) {
    for (double w : {0.3, 0.6, increasing ? 0.9 : 0.5, 1.2}) {
      s += std::to_string(w) + "," + std::to_string(h) +
           ",0.1,0,0.2,90,0.9,180,1.5,-90,0.8,90,0.1,0\n";
    }
  }
  return s;
}
}  // namespace

TEST(CliBasics, VersionHelpAndUnknownSubcommand) {
  EXPECT_EQ(run_dicamp("--version").exit_code, 0);
  const auto help = run_dicamp("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("seaway"), std::string::npos);
  const auto sub = run_dicamp("seaway --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("--sea-state"), std::string::npos);
  const auto bad = run_dicamp("sail");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("valid subcommands are"), std::string::npos);
  EXPECT_EQ(run_dicamp("").exit_code, 2);
  EXPECT_EQ(run_dicamp("seaway --no-such-flag").exit_code, 2);
}

TEST(CliSeaway, WritesCsvWithUnitsAndDeckPoint) {
  const std::string d = scratch_dir("seaway_csv");
  const auto r = run_dicamp(
      "seaway --sea-state 5 --heading-deg 120 --speed-kn 15 --duration-s 60 "
      "--rate-hz 20 --seed 1 --point -42,0,-5.5 --out " +
      d + "/m.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = dicamp::campaign::read_numeric_csv(d + "/m.csv");
  EXPECT_EQ(t.rows.size(), 1201u);
  for (const char* c : {"time_s", "wave_m", "surge_m", "heave_m", "roll_deg", "pitch_deg",
                        "yaw_deg", "point_az_m_s2", "point_vz_m_s", "energy_index"})
    EXPECT_GE(t.column(c), 0) << c;
  EXPECT_DOUBLE_EQ(t.rows[20][0], 1.0);
}

TEST(CliSeaway, WritesHdf5WithUnitAttributes) {
  const std::string d = scratch_dir("seaway_h5");
  const auto r =
      run_dicamp("seaway --sea-state 4 --duration-s 30 --rate-hz 10 --out " + d + "/m.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  dicamp::campaign::H5Reader h5(d + "/m.h5");
  EXPECT_EQ(h5.read_doubles("/record/heave_m").size(), 301u);
  EXPECT_EQ(h5.attr_string("/record/roll_deg", "unit"), "deg");
}

TEST(CliSeaway, SameSeedGivesIdenticalFilesDifferentSeedDoesNot) {
  const std::string d = scratch_dir("seaway_seed");
  const std::string common = "seaway --sea-state 5 --heading-deg 30 --duration-s 100 --rate-hz 5 ";
  ASSERT_EQ(run_dicamp(common + "--seed 7 --out " + d + "/a.csv").exit_code, 0);
  ASSERT_EQ(run_dicamp(common + "--seed 7 --out " + d + "/b.csv").exit_code, 0);
  ASSERT_EQ(run_dicamp(common + "--seed 8 --out " + d + "/c.csv").exit_code, 0);
  EXPECT_EQ(dicamp::test::slurp(d + "/a.csv"), dicamp::test::slurp(d + "/b.csv"));
  EXPECT_NE(dicamp::test::slurp(d + "/a.csv"), dicamp::test::slurp(d + "/c.csv"));
}

TEST(CliSeaway, StatsPrintSpectralAndSampledSideBySide) {
  const auto r =
      run_dicamp("seaway --sea-state 5 --heading-deg 90 --duration-s 3600 --rate-hz 4 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"spectral", "sampled", "Hs at reference point", "Tz encountered",
                        "roll significant amplitude", "quiescent windows"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(CliSeaway, MeasuredRecordReadsBackOwnOutput) {
  const std::string d = scratch_dir("seaway_measured");
  ASSERT_EQ(run_dicamp("seaway --sea-state 5 --duration-s 100 --rate-hz 10 --out " + d + "/m.csv")
                .exit_code,
            0);
  const auto r = run_dicamp("seaway --measured " + d +
                            "/m.csv --duration-s 50 --rate-hz 10 --out " + d + "/r.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = dicamp::campaign::read_numeric_csv(d + "/m.csv");
  const auto b = dicamp::campaign::read_numeric_csv(d + "/r.csv");
  // The C2 spline passes through the samples: same values at the same times (1e-9 of a metre).
  for (std::size_t i = 0; i < b.rows.size(); i += 13)
    for (int c = 2; c < 8; ++c) EXPECT_NEAR(a.rows[i][c], b.rows[i][c], 1e-9);
}

TEST(CliSeaway, SinusoidalMotion) {
  const std::string d = scratch_dir("seaway_sin");
  const auto r = run_dicamp(
      "seaway --sinusoid roll:5:10:0 --sinusoid heave:1:8:90 --duration-s 20 "
      "--rate-hz 4 --out " +
      d + "/s.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = dicamp::campaign::read_numeric_csv(d + "/s.csv");
  const int roll = t.column("roll_deg");
  EXPECT_NEAR(t.rows[0][roll], 5.0, 1e-9);                        // 5 deg cos(0)
  EXPECT_NEAR(t.rows[10][roll], 5.0 * std::cos(M_PI / 2), 1e-9);  // t = 2.5 s
}

// ---- bad input: exit 2, a message naming file, line and key, nothing written -------------------

TEST(CliSeawayBadInput, UnknownSeaState) {
  const std::string d = scratch_dir("bad_ss");
  const auto r = run_dicamp("seaway --sea-state 7 --out " + d + "/m.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sea-state 7: unknown sea state (valid values are 0-1, 2, 3, 4, 5)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d + "/m.csv"));
}

TEST(CliSeawayBadInput, NegativeHs) {
  const auto r = run_dicamp("seaway --hs-m -1 --tp-s 8 --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--hs-m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--hs-m -1: must be in (0, 30]"), std::string::npos) << r.err;
}

// Wave frequencies far beyond any ship-motion sea overflowed the motion evaluator's node index
// (found by fuzzing the case reader; the seaway flags reached the same evaluator unchecked).
TEST(CliSeawayBadInput, WaveFrequenciesBeyondAShipMotionSea) {
  const auto tiny_period = run_dicamp("seaway --hs-m 1 --tp-s 1e-20 --stats");
  EXPECT_EQ(tiny_period.exit_code, 2) << tiny_period.out;
  EXPECT_NE(tiny_period.err.find("99.9 % energy frequency"), std::string::npos) << tiny_period.err;
  const auto huge_omega = run_dicamp("seaway --sea-state 5 --omega-max-rad-s 1e12 --stats");
  EXPECT_EQ(huge_omega.exit_code, 2) << huge_omega.out;
  EXPECT_NE(huge_omega.err.find("--omega-max-rad-s 1e+12: must be in [0, 30]"), std::string::npos)
      << huge_omega.err;
}

TEST(CliSeawayBadInput, RaoFrequenciesNotIncreasing) {
  const std::string d = scratch_dir("bad_rao");
  write_text(d + "/rao.csv", rao_csv(false));
  const auto r = run_dicamp("seaway --sea-state 3 --rao " + d + "/rao.csv --out " + d + "/m.csv");
  EXPECT_EQ(r.exit_code, 2);
  // Line 3 header comment + header, first heading block: 0.3 (line 3), 0.6 (4), 0.5 (5).
  EXPECT_NE(r.err.find("rao.csv:5: column 'omega_rad_s' = 0.5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d + "/m.csv"));
}

TEST(CliSeawayBadInput, GoodRaoTableIsUsed) {
  const std::string d = scratch_dir("good_rao");
  write_text(d + "/rao.csv", rao_csv(true));
  const auto r = run_dicamp("seaway --sea-state 3 --rao " + d + "/rao.csv --duration-s 10 --out " +
                            d + "/m.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliSeawayBadInput, MalformedCsvRow) {
  const std::string d = scratch_dir("bad_row");
  std::string s = rao_csv(true);
  s.replace(s.find("0.9,180"), 3, "0.x");
  write_text(d + "/rao.csv", s);
  const auto r = run_dicamp("seaway --sea-state 3 --rao " + d + "/rao.csv --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rao.csv:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a number"), std::string::npos) << r.err;
}

TEST(CliSeawayBadInput, MissingFiles) {
  auto r = run_dicamp("seaway --sea-state 3 --ship /nonexistent/ship.toml --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such file: /nonexistent/ship.toml"), std::string::npos) << r.err;
  r = run_dicamp("seaway --measured /nonexistent/m.csv --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

TEST(CliSeawayBadInput, ShipFileKeyErrorsNameLineAndKey) {
  const std::string d = scratch_dir("bad_ship");
  std::string ship = dicamp::test::slurp(kShip);
  std::string neg = ship;
  neg.replace(neg.find("gm_m = 1.1"), 10, "gm_m = -1.1");
  write_text(d + "/neg.toml", neg);
  auto r = run_dicamp("seaway --sea-state 3 --ship " + d + "/neg.toml --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("neg.toml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hull.gm_m"), std::string::npos) << r.err;

  // A misspelt optional key is an unknown key; a misspelt required key is also reported missing.
  std::string typo = ship;
  typo.replace(typo.find("roll_damping_ratio"), 18, "roll_damping");
  write_text(d + "/typo.toml", typo);
  r = run_dicamp("seaway --sea-state 3 --ship " + d + "/typo.toml --stats");
  EXPECT_EQ(r.exit_code, 2);
  // Line numbers from the file's text, so that comment edits in the frigate file keep the test.
  auto line_of = [](const std::string& text, const std::string& what) {
    return std::to_string(
        std::count(text.begin(), text.begin() + static_cast<long>(text.find(what)), '\n') + 1);
  };
  EXPECT_NE(
      r.err.find("typo.toml:" + line_of(typo, "roll_damping") + ": hull.roll_damping: unknown key"),
      std::string::npos)
      << r.err;
  std::string missing = ship;
  missing.replace(missing.find("beam_m"), 6, "bean_m");
  write_text(d + "/missing.toml", missing);
  r = run_dicamp("seaway --sea-state 3 --ship " + d + "/missing.toml --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.toml:" + line_of(missing, "[hull]") +
                       ": hull.beam_m: missing required key (found unknown key 'bean_m' at line " +
                       line_of(missing, "bean_m") + ": misspelt?)"),
            std::string::npos)
      << r.err;

  write_text(d + "/syntax.toml", "[hull\nlength_m = 3\n");
  r = run_dicamp("seaway --sea-state 3 --ship " + d + "/syntax.toml --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("syntax.toml:1"), std::string::npos) << r.err;
}

TEST(CliSeawayBadInput, UnknownOutputFormatAndSpectrum) {
  auto r = run_dicamp("seaway --sea-state 3 --out m.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown output format"), std::string::npos) << r.err;
  r = run_dicamp("seaway --sea-state 3 --spectrum jonswapp --stats");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("valid values are bretschneider, ittc, jonswap, pierson_moskowitz"),
            std::string::npos)
      << r.err;
}

TEST(CliSeaway, UserSeaStateTable) {
  const std::string d = scratch_dir("seaway_table");
  write_text(d + "/ss.toml",
             "[[sea_state]]\nname = \"6\"\nhs_m = 5.0\ntp_s = 12.4\nwind_speed_kn = 50\n");
  const auto r = run_dicamp("seaway --sea-state-table " + d +
                            "/ss.toml --sea-state 6 "
                            "--duration-s 3600 --rate-hz 2 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Hs at reference point (m)                4.99"), std::string::npos)
      << r.out;
  write_text(d + "/bad.toml", "[[sea_state]]\nname = \"6\"\nhs_m = -5.0\ntp_s = 12.4\n");
  const auto b = run_dicamp("seaway --sea-state-table " + d + "/bad.toml --sea-state 6 --stats");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("bad.toml:3: sea_state[0].hs_m = -5: must be in (0, 30]"), std::string::npos)
      << b.err;
}
