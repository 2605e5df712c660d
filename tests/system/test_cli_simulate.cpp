// `dicamp simulate` end to end and bad aircraft/case input.
#include <gtest/gtest.h>

#include <filesystem>

#include "campaign/io/csv_io.hpp"
#include "cli_runner.hpp"

using dicamp::test::run_dicamp;
using dicamp::test::scratch_dir;
using dicamp::test::slurp;
using dicamp::test::write_text;

namespace {
const std::string kRoot = DICAMP_SOURCE_DIR;
const std::string kAircraft = kRoot + "/configs/aircraft/helo_10t.toml";

// A short case in `dir` pointing at `aircraft`.
std::string write_case(const std::string& dir, const std::string& aircraft,
                       const std::string& extra = "", const std::string& surface = "dry") {
  const std::string path = dir + "/case.toml";
  write_text(path, "[case]\nname = \"t\"\naircraft = \"" + aircraft + "\"\nship = \"" + kRoot +
                       "/configs/ships/frigate_3200t.toml\"\nduration_s = 5.0\nramp_s = 2.0\n"
                       "[operation]\nsurface = \"" +
                       surface +
                       "\"\n"
                       "[motion]\nkind = \"seaway\"\nsea_state = \"4\"\nheading_deg = 90.0\n" +
                       extra);
  return path;
}

// The reference aircraft with one text replacement.
std::string aircraft_with(const std::string& dir, const std::string& from, const std::string& to) {
  std::string a = slurp(kAircraft);
  const auto at = a.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  a.replace(at, from.size(), to);
  write_text(dir + "/aircraft.toml", a);
  return dir + "/aircraft.toml";
}

int line_of(const std::string& file, const std::string& text) {
  const std::string s = slurp(file);
  return 1 +
         static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(s.find(text)), '\n'));
}
}  // namespace

TEST(CliSimulate, RunsTheReferenceCaseAndWritesChannels) {
  const std::string d = scratch_dir("sim_ok");
  const auto r = run_dicamp("simulate " + write_case(d, kAircraft) +
                            " --channels 'tire.*.fz,gear.*.oleo.force' --out " + d + "/o.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("real-time factor"), std::string::npos);
  const auto t = dicamp::campaign::read_numeric_csv(d + "/o.csv");
  EXPECT_GE(t.column("tire.main_left.fz"), 0);
  EXPECT_GE(t.column("gear.nose.oleo.force"), 0);
  EXPECT_EQ(t.rows.size(), 140u);  // 7 s at 20 Hz
  const auto l = run_dicamp("simulate " + write_case(d, kAircraft) + " --list-channels");
  EXPECT_NE(l.out.find("aircraft.roll_rel_deg [deg]"), std::string::npos);
}

TEST(CliSimulateBadInput, MissingStation) {
  const std::string d = scratch_dir("sim_no_station");
  write_text(d + "/aircraft.toml",
             "[aircraft]\nname = \"x\"\nmass_kg = 1000.0\n[aircraft.inertia]\n"
             "ixx_kg_m2 = 1.0\niyy_kg_m2 = 1.0\nizz_kg_m2 = 1.0\n");
  const auto r = run_dicamp("simulate " + write_case(d, d + "/aircraft.toml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("aircraft.toml:1: station: at least one [[station]] is required"),
            std::string::npos)
      << r.err;
}

TEST(CliSimulateBadInput, NegativeStiffness) {
  const std::string d = scratch_dir("sim_neg_k");
  const std::string a = aircraft_with(d, "k1_n_m = 9.0e5", "k1_n_m = -9.0e5");
  const auto r = run_dicamp("simulate " + write_case(d, a));
  EXPECT_EQ(r.exit_code, 2);
  const std::string want =
      "aircraft.toml:" + std::to_string(line_of(a, "k1_n_m = -9.0e5")) +
      ": station[1].tire.stiffness_stage[0].k1_n_m = -9e+05: must be in (0, 1e+10]";
  EXPECT_NE(r.err.find(want), std::string::npos) << r.err << "\nwanted: " << want;
}

TEST(CliSimulateBadInput, NegativeStroke) {
  const std::string d = scratch_dir("sim_neg_stroke");
  const std::string a = aircraft_with(d, "stroke_max_m = 0.30", "stroke_max_m = -0.30");
  const auto r = run_dicamp("simulate " + write_case(d, a));
  EXPECT_EQ(r.exit_code, 2);
  const std::string want = "aircraft.toml:" + std::to_string(line_of(a, "stroke_max_m = -0.30")) +
                           ": station[0].oleo.stroke_max_m = -0.3: must be in (0, 10]";
  EXPECT_NE(r.err.find(want), std::string::npos) << r.err << "\nwanted: " << want;
}

TEST(CliSimulateBadInput, UnknownSurface) {
  const std::string d = scratch_dir("sim_surface");
  const std::string c = write_case(d, kAircraft, "", "icy");
  const auto r = run_dicamp("simulate " + c);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.err.find("case.toml:" + std::to_string(line_of(c, "surface")) +
                 ": operation.surface = \"icy\": unknown value (valid values are dry, wet, oily)"),
      std::string::npos)
      << r.err;
}

TEST(CliSimulateBadInput, UnknownKeyAndBadFreeze) {
  const std::string d = scratch_dir("sim_keys");
  const std::string a =
      aircraft_with(d, "unsprung_mass_kg = 50.0", "unsprung_mass_kg = 50.0\nunsprung_mas_kg = 5.0");
  auto r = run_dicamp("simulate " + write_case(d, a));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("station[0].unsprung_mas_kg: unknown key"), std::string::npos) << r.err;
  const std::string c = write_case(d, kAircraft, "[solver]\nfreeze = [\"station:tail\"]\n");
  r = run_dicamp("simulate " + c);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("solver.freeze"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no station named tail"), std::string::npos) << r.err;
}

TEST(CliSimulate, DivergingCaseExitsOneWithReasonAndTime) {
  const std::string d = scratch_dir("sim_diverge");
  const auto r = run_dicamp("simulate " + write_case(d, kAircraft, "[solver]\nmax_steps = 200\n"));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("case diverged"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("t = "), std::string::npos) << r.err;
}

TEST(CliSimulate, LimitExceedanceStopsTheCaseWhenAsked) {
  const std::string d = scratch_dir("sim_limit");
  const std::string a = aircraft_with(d, "roll_rel_deg = 5.0", "roll_rel_deg = 0.01");
  const std::string c = write_case(d, a);
  std::string text = slurp(c);
  text.replace(text.find("[operation]\n"), 12, "[operation]\nstop_on_limit = true\n");
  write_text(c, text);
  const auto r = run_dicamp("simulate " + c);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("limit exceeded: aircraft.roll_rel_deg"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("event limit_exceeded"), std::string::npos) << r.out;
}

TEST(CliSimulateBadInput, SecuringReferencesMustExist) {
  const std::string d = scratch_dir("sim_securing");
  const std::string c = write_case(d, kAircraft,
                                   "[securing]\nprobe = \"engaged\"\n[[securing.lashing]]\n"
                                   "name = \"l1\"\naircraft_point = \"nowhere\"\n"
                                   "deck_point = \"eye_fwd_left\"\nstiffness_n_m = 1e6\n");
  auto r = run_dicamp("simulate " + c);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("case.toml:" + std::to_string(line_of(c, "aircraft_point")) +
                       ": securing.lashing[0].aircraft_point = \"nowhere\""),
            std::string::npos)
      << r.err;
  const std::string c2 = write_case(
      d, kAircraft,
      "[securing]\n[[securing.lashing]]\nname = \"l1\"\n"
      "aircraft_point = \"lash_fwd_left\"\ndeck_point = \"eye_fwd_left\"\n"
      "stiffness_n_m = 1e6\nmode = \"pretensioned\"\npretension_n = 1e4\nslack_m = 0.1\n");
  r = run_dicamp("simulate " + c2);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("securing.lashing[0].slack_m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("contradicts"), std::string::npos) << r.err;
}

TEST(CliSimulate, PeakWindowKeepsTheFortySecondsAroundThePeak) {
  const std::string d = scratch_dir("sim_window");
  const std::string c = write_case(d, kAircraft);
  std::string text = slurp(c);
  text.replace(text.find("duration_s = 5.0"), 16, "duration_s = 60.0");
  write_text(c, text);
  const auto r = run_dicamp("simulate " + c +
                            " --channels 'tire.*.fz' --peak-window-s 10 "
                            "--peak-channel tire.main_left.fz --out " +
                            d + "/w.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = dicamp::campaign::read_numeric_csv(d + "/w.csv");
  // 10 s at 20 Hz around the peak (201 samples unless the peak sits near the record's ends).
  EXPECT_LE(t.rows.size(), 201u);
  EXPECT_GE(t.rows.size(), 100u);
  const int fz = t.column("tire.main_left.fz");
  double peak = 0;
  for (const auto& row : t.rows) peak = std::max(peak, row[static_cast<std::size_t>(fz)]);
  const auto full = run_dicamp("simulate " + c + " --channels 'tire.main_left.fz'");
  EXPECT_NE(full.out.find(std::to_string(static_cast<long>(peak)).substr(0, 4)), std::string::npos)
      << full.out;
  const auto bad = run_dicamp("simulate " + c + " --peak-window-s 10");
  EXPECT_EQ(bad.exit_code, 2);
}
