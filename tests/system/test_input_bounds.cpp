// Issue 18, end to end: every input bounded. The hang and crash inputs of the mutation study
// (damping 1e308, stiffness 9.2e18, duration_s / ramp_s = 1e308) end at once with exit 2; a bad
// number or name in an aircraft, ship or case file is said once at plan time with file, line
// and key, and nothing is written; a case over its time budget is marked failed with the
// reason while the campaign finishes; a result that HDF5 cannot build fails its case, not the
// run; empty path arguments are usage errors; a lost store is rebuilt from the result files.
// The in-process sweep over every numeric key is tests/unit/test_ranges.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign_support.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
using dicamp::campaign::CampaignStore;
using dicamp::campaign::StoreAccess;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// `text` with the first occurrence of `from` replaced (the test fails if there is none).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

int line_of(const std::string& text, const std::string& part) {
  const auto at = text.find(part);
  return at == std::string::npos
             ? -1
             : 1 + static_cast<int>(
                       std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

const std::string kHelo = slurp(source_path("configs/aircraft/helo_10t.toml"));
const std::string kFrigate = source_path("configs/ships/frigate_3200t.toml");

// A short fixed-ship case on `aircraft` (a path).
std::string short_case(const std::string& aircraft, const std::string& extra = "") {
  return "[case]\nname = \"bounds\"\naircraft = \"" + aircraft + "\"\nship = \"" + kFrigate +
         "\"\nduration_s = 1.0\nramp_s = 0.0\noutput_rate_hz = 10.0\n[motion]\nkind = \"fixed\"\n" +
         extra;
}

struct Timed {
  CliResult r;
  double s;
};
// Runs dicamp under `timeout` so that a regression hangs for 60 s, not for ever (exit 124).
Timed timed(const std::string& args, const std::string& workdir = DICAMP_TEST_TMP) {
  static int counter = 0;
  const std::string base = std::string(DICAMP_TEST_TMP) + "/bounds_" + std::to_string(::getpid()) +
                           "_" + std::to_string(counter++);
  const std::string cmd = "cd '" + workdir + "' && timeout 60 '" + std::string(DICAMP_EXE) + "' " +
                          args + " >'" + base + ".out' 2>'" + base + ".err'";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  Timed t;
  t.s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  t.r.out = slurp(base + ".out");
  t.r.err = slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return t;
}

// ---- the hang and crash inputs -----------------------------------------------------------------

TEST(InputBounds, HangInputsOfTheIssueAreRejectedAtOnce) {
  const std::string dir = scratch_dir("bounds_hang");
  struct Input {
    const char* what;
    std::string from, to;
    bool in_case;  // the case file, else the aircraft file
    std::string key;
  };
  const std::vector<Input> inputs = {
      {"aircraft damping 1e308", "coefficient = 20000.0", "coefficient = 1e308", false,
       "station[0].oleo.compression_damping[0].coefficient"},
      {"tire stiffness 9.2e18", "k1_n_m = 5.0e5", "k1_n_m = 9.2e18", false,
       "station[0].tire.stiffness_stage[0].k1_n_m"},
      {"probe stiffness 9.2e18", "vertical_stiffness_n_m = 5.0e6",
       "vertical_stiffness_n_m = 9.2e18", false, "probe.vertical_stiffness_n_m"},
      {"tire damping 1e308", "vertical_damping_n_s_m = 1500.0", "vertical_damping_n_s_m = 1e308",
       false, "station[0].tire.vertical_damping_n_s_m"},
      {"duration_s 1e308", "duration_s = 1.0", "duration_s = 1e308", true, "case.duration_s"},
      {"ramp_s 1e308", "ramp_s = 0.0", "ramp_s = 1e308", true, "case.ramp_s"},
  };
  for (const Input& in : inputs) {
    const std::string air = dir + "/aircraft.toml", cas = dir + "/case.toml";
    const std::string air_text = in.in_case ? kHelo : replaced(kHelo, in.from, in.to);
    const std::string case_text =
        in.in_case ? replaced(short_case(air), in.from, in.to) : short_case(air);
    write_text(air, air_text);
    write_text(cas, case_text);
    const std::string file = in.in_case ? cas : air;
    const int line = line_of(in.in_case ? case_text : air_text, in.to);
    for (const char* cmd : {"simulate", "quasistatic"}) {
      const Timed t = timed(std::string(cmd) + " '" + cas + "'");
      EXPECT_EQ(t.r.exit_code, 2) << in.what << " (" << cmd << "): " << t.r.err;
      EXPECT_LT(t.s, 5.0) << in.what << " (" << cmd << ")";
      EXPECT_TRUE(contains(t.r.err, file + ":" + std::to_string(line) + ": " + in.key))
          << in.what << ": " << t.r.err;
    }
  }
}

// quasistatic held the whole series in memory: a 1e6 s case at 1 kHz is 1e9 samples.
TEST(InputBounds, QuasistaticSeriesTooLongIsBadInput) {
  const std::string dir = scratch_dir("bounds_qs_long");
  write_text(dir + "/case.toml",
             replaced(replaced(short_case(source_path("configs/aircraft/helo_10t.toml")),
                               "duration_s = 1.0", "duration_s = 1e6"),
                      "output_rate_hz = 10.0", "output_rate_hz = 1000.0"));
  const Timed t = timed("quasistatic case.toml", dir);
  EXPECT_EQ(t.r.exit_code, 2) << t.r.err;
  EXPECT_TRUE(contains(t.r.err, "case.toml: case.duration_s = ")) << t.r.err;
  EXPECT_TRUE(contains(t.r.err, "quasi-static samples")) << t.r.err;
  EXPECT_LT(t.s, 5.0);
}

// ---- plan time: a bad number or name said once, nothing written ------------------------------

std::string campaign_on(const std::string& aircraft, const std::string& extra = "") {
  return replaced(tiny_campaign("bounds", 2, 1, 1.0, extra),
                  source_path("configs/aircraft/helo_10t.toml"), aircraft);
}

TEST(InputBounds, BadAircraftValueIsOneErrorAtPlanTimeAndNothingIsWritten) {
  const std::string dir = scratch_dir("bounds_plan");
  const std::string air_text = replaced(kHelo, "mass_kg = 10000.0", "mass_kg = 1e308");
  write_text(dir + "/aircraft.toml", air_text);
  write_text(dir + "/c.toml", campaign_on(dir + "/aircraft.toml"));
  const std::string where =
      dir + "/aircraft.toml:" + std::to_string(line_of(air_text, "mass_kg = 1e308")) +
      ": aircraft.mass_kg";
  const CliResult plan = run_dicamp("plan c.toml --no-calibrate", dir);
  EXPECT_EQ(plan.exit_code, 2) << plan.err;
  EXPECT_TRUE(contains(plan.err, where + " = 1e+308: must be in [1, 1e+05]")) << plan.err;
  const CliResult run = run_dicamp("run c.toml --out out", dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(contains(run.err, where)) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

// The same bad value when every combination sets another key of the aircraft file: still the
// file's own line. Before: the planner read a re-written copy of the file, and the error named
// "aircraft.toml (resolved by c.toml):11", a line of that copy (the file has it at line 9).
TEST(InputBounds, BadAircraftValueUnderALevelIsNamedAtTheFilesOwnLine) {
  const std::string dir = scratch_dir("bounds_plan_level");
  const std::string air_text = replaced(kHelo, "mass_kg = 10000.0", "mass_kg = 1e308");
  write_text(dir + "/aircraft.toml", air_text);
  write_text(dir + "/c.toml",
             campaign_on(dir + "/aircraft.toml",
                         "[[axis]]\nname = \"pre\"\n"
                         "key = \"aircraft_file.station[0].oleo.precharge_pressure_pa\"\n"
                         "values = [1.9e6, 2.0e6]\np = [0.5, 0.5]\n"));
  const std::string where =
      dir + "/aircraft.toml:" + std::to_string(line_of(air_text, "mass_kg = 1e308")) +
      ": aircraft.mass_kg = 1e+308: must be in [1, 1e+05]";
  const CliResult plan = run_dicamp("plan c.toml --no-calibrate", dir);
  EXPECT_EQ(plan.exit_code, 2) << plan.err;
  EXPECT_TRUE(contains(plan.err, where)) << plan.err;
  EXPECT_FALSE(contains(plan.err, "resolved by")) << plan.err;
}

// Level values go through the case reader's rules, and the error names the campaign file's line.
TEST(InputBounds, OverriddenValuesAreCheckedAgainstTheCampaignLine) {
  const std::string dir = scratch_dir("bounds_override");
  const std::string helo = source_path("configs/aircraft/helo_10t.toml");
  for (const auto& [extra, key] : std::vector<std::pair<std::string, std::string>>{
           {"[[axis]]\nname = \"len\"\nkey = \"case.duration_s\"\nvalues = [1.0, 1e308]\np = [0.5, "
            "0.5]\n",
            "values[1]"},
           {"[[axis]]\nname = \"mass\"\nkey = "
            "\"aircraft_file.station[0].oleo.precharge_pressure_pa\"\n"
            "values = [1.9e6, inf]\np = [0.5, 0.5]\n",
            "values[1]"},
           {"[[axis]]\nname = \"nm\"\nkey = \"aircraft_file.aircraft.name\"\nvalues = [\"a/b\"]\np "
            "= [1.0]\n",
            "values[0]"}}) {
    const std::string text = campaign_on(helo, extra);
    write_text(dir + "/c.toml", text);
    const CliResult r = run_dicamp("plan c.toml --no-calibrate", dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const int line = line_of(text, extra.substr(0, 20)) + 3;  // the values line of the axis
    EXPECT_TRUE(contains(r.err, "c.toml:" + std::to_string(line) + ": axis[2]." + key)) << r.err;
  }
}

TEST(InputBounds, NamesWithNulSlashOrOver64CharactersAreBadInput) {
  const std::string dir = scratch_dir("bounds_names");
  struct Bad {
    std::string from, to, key, rule;
  };
  for (const Bad& b : std::vector<Bad>{
           {"name = \"helo_10t\"", "name = \"helo\\u0000\"", "aircraft.name", "control characters"},
           {"name = \"nose\"", "name = \"no/se\"", "station[0].name", "'/'"},
           {"name = \"tail_bumper\"", "name = \"" + std::string(65, 't') + "\"", "point[4].name",
            "at most 64"}}) {
    const std::string air_text = replaced(kHelo, b.from, b.to);
    write_text(dir + "/aircraft.toml", air_text);
    write_text(dir + "/c.toml", campaign_on(dir + "/aircraft.toml"));
    const CliResult r = run_dicamp("plan c.toml --no-calibrate", dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(
        contains(r.err, "aircraft.toml:" + std::to_string(line_of(air_text, b.to)) + ": " + b.key))
        << r.err;
    EXPECT_TRUE(contains(r.err, b.rule)) << r.err;
  }
  // The ship's name alike.
  const std::string ship_text =
      replaced(slurp(kFrigate), "name = \"frigate_3200t\"", "name = \"f/g\"");
  write_text(dir + "/ship.toml", ship_text);
  write_text(dir + "/c.toml", replaced(campaign_on(source_path("configs/aircraft/helo_10t.toml")),
                                       kFrigate, dir + "/ship.toml"));
  const CliResult r = run_dicamp("plan c.toml --no-calibrate", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(
      contains(r.err, "ship.toml:" + std::to_string(line_of(ship_text, "f/g")) + ": ship.name"))
      << r.err;
}

// ---- usage ---------------------------------------------------------------------------------

TEST(InputBounds, EmptyPathArgumentsAreUsageErrors) {
  const std::string dir = scratch_dir("bounds_empty");
  write_text(dir + "/c.toml", tiny_campaign("empty", 1, 1));
  for (const char* args :
       {"run c.toml --out ''", "run c.toml -o ''", "plan c.toml --list '' --no-calibrate",
        "report out -o ''", "report out -o r.html --compare ''", "status ''", "simulate ''",
        "simulate c.toml --out ''"}) {
    const CliResult r = run_dicamp(args, dir);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "empty")) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/campaign.sqlite"));
  EXPECT_FALSE(fs::exists(dir + "/cases"));
}

// ---- messages that refer to another file ---------------------------------------------------

TEST(InputBounds, MissingReferencedFileNamesTheReferringLine) {
  const std::string dir = scratch_dir("bounds_missing");
  write_text(dir + "/case.toml", short_case("nope.toml"));
  const CliResult r = run_dicamp("simulate case.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(
      r.err, "case.toml:3: case.aircraft = \"nope.toml\": no such file: " + dir + "/nope.toml"))
      << r.err;
}

TEST(InputBounds, QuasistaticGearLayoutErrorNamesTheAircraftFile) {
  const std::string dir = scratch_dir("bounds_qs_gear");
  const std::string air = replaced(replaced(kHelo, "name = \"main_left\"", "name = \"port\""),
                                   "name = \"main_right\"", "name = \"starboard\"");
  write_text(dir + "/aircraft.toml", air);
  write_text(dir + "/case.toml", short_case(dir + "/aircraft.toml"));
  const CliResult r = run_dicamp("quasistatic case.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  // At the line of the station that is off the centreline and not named main* (the mutation
  // study: a line was missing).
  EXPECT_TRUE(
      contains(r.err, dir + "/aircraft.toml:" + std::to_string(line_of(air, "name = \"port\"")) +
                          ": station[1].name = \"port\": "))
      << r.err;
  EXPECT_TRUE(contains(r.err, "two main-gear stations")) << r.err;
}

// ---- found by the mutation study (tests/system/test_mutations_long.cpp) ----------------------

// `text` without the table that starts at the line `header` (up to the next table).
std::string without_table(const std::string& text, const std::string& header) {
  const auto at = text.find("\n" + header + "\n");
  EXPECT_NE(at, std::string::npos) << header;
  if (at == std::string::npos) return text;
  const auto end = text.find("\n[", at + 1);
  return text.substr(0, at + 1) + (end == std::string::npos ? "" : text.substr(end + 1));
}

// A case that names a part the aircraft or ship file lacks (a table cut off, a misspelt name):
// the error names the case line and the other file. Before, only the case line: a truncated
// aircraft file read as a mistake in the case.
TEST(InputBounds, CaseReferenceToAMissingPartNamesTheOtherFile) {
  const std::string dir = scratch_dir("bounds_parts");
  write_text(dir + "/noprobe.toml", without_table(kHelo, "[probe]"));
  write_text(dir + "/ship.toml", without_table(slurp(kFrigate), "[deck.positions]"));
  struct Ref {
    std::string aircraft, ship, extra, key, file;
  };
  const std::string helo = source_path("configs/aircraft/helo_10t.toml");
  for (const Ref& r : std::vector<Ref>{
           {dir + "/noprobe.toml", kFrigate, "[securing]\nprobe = \"engaged\"\n",
            "securing.probe = \"engaged\"", dir + "/noprobe.toml"},
           {helo, dir + "/ship.toml", "[operation]\nposition = \"dla\"\n",
            "operation.position = \"dla\"", dir + "/ship.toml"},
           {helo, kFrigate,
            "[[clearance]]\nname = \"c\"\naircraft_point = \"tail_bumper\"\nship_object = "
            "\"nope\"\n",
            "clearance[0].ship_object = \"nope\"", kFrigate},
           {helo, kFrigate,
            "[[clearance]]\nname = \"c\"\naircraft_point = \"nope\"\nship_object = "
            "\"deck_edge_aft\"\n",
            "clearance[0].aircraft_point = \"nope\"", helo},
           {helo, kFrigate,
            "[securing]\n[[securing.lashing]]\nname = \"l\"\naircraft_point = \"tail_bumper\"\n"
            "deck_point = \"nope\"\nstiffness_n_m = 1e6\n",
            "securing.lashing[0].deck_point = \"nope\"", kFrigate}}) {
    const std::string text = replaced(short_case(r.aircraft, r.extra), kFrigate, r.ship);
    write_text(dir + "/case.toml", text);
    const std::string value = r.key.substr(r.key.find('"'));
    const int line = line_of(text, value);
    for (const char* cmd : {"simulate", "quasistatic"}) {
      const CliResult res = run_dicamp(std::string(cmd) + " case.toml", dir);
      EXPECT_EQ(res.exit_code, 2) << r.key << ": " << res.err;
      EXPECT_TRUE(
          contains(res.err, "error: case.toml:" + std::to_string(line) + ": " + r.key + ": "))
          << res.err;
      EXPECT_TRUE(contains(res.err, r.file)) << r.key << ": " << res.err;
    }
  }
}

// [output] channels / peak_channels that match no channel of the model: said at their line of
// the case file (before: "channels '...': no channel matches", no file), before the run.
TEST(InputBounds, OutputChannelsMatchingNothingNameTheCaseLine) {
  const std::string dir = scratch_dir("bounds_channels");
  const std::string helo = source_path("configs/aircraft/helo_10t.toml");
  for (const auto& [extra, key] : std::vector<std::pair<std::string, std::string>>{
           {"[output]\nchannels = \"nope.*\"\n", "output.channels = \"nope.*\""},
           {"[output]\nchannels = \"gear.*\"\npeak_window_s = 1.0\npeak_channels = \"nope\"\n",
            "output.peak_channels = \"nope\""}}) {
    const std::string text = short_case(helo, extra);
    write_text(dir + "/case.toml", text);
    const CliResult r = run_dicamp("simulate case.toml --out out.csv", dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const int line = line_of(text, key.substr(key.find('"')));
    EXPECT_TRUE(contains(
        r.err, "error: case.toml:" + std::to_string(line) + ": " + key + ": no channel matches"))
        << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.csv"));
  }
  // The flag's pattern is the flag's error.
  const CliResult r = run_dicamp("simulate case.toml --channels 'x*'", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--channels 'x*': no channel matches")) << r.err;
}

// An aircraft whose CG is not inside its wheels' footprint with a static turnover angle of 5 deg
// (campaign/config/physical_ranges.hpp) could not stand on a deck: exit 2 at the station's attach_m
// (or the case's cg_offset_m). Before: a main gear's y of 0 (CG 4 cm inside, 1.2 deg) loaded,
// turned over in the ramp-in of a sea-state-5 case ("diverged", exit 1), and quasistatic named no
// line; a main gear across the centreline loaded too.
TEST(InputBounds, AircraftThatCannotStandIsBadInput) {
  const std::string dir = scratch_dir("bounds_footprint");
  const std::string helo = source_path("configs/aircraft/helo_10t.toml");
  for (const std::string attach :
       {"attach_m = [-1.1, 0.0, 0.80]", "attach_m = [-1.1, 1.55, 0.80]"}) {
    const std::string air = replaced(kHelo, "attach_m = [-1.1, -1.55, 0.80]", attach);
    write_text(dir + "/aircraft.toml", air);
    write_text(dir + "/case.toml", short_case(dir + "/aircraft.toml"));
    write_text(dir + "/c.toml", campaign_on(dir + "/aircraft.toml"));
    const std::string where =
        dir + "/aircraft.toml:" + std::to_string(line_of(air, attach)) + ": station[1].attach_m = ";
    for (const char* cmd :
         {"simulate case.toml", "quasistatic case.toml", "plan c.toml --no-calibrate"}) {
      const CliResult r = run_dicamp(cmd, dir);
      EXPECT_EQ(r.exit_code, 2) << attach << ", " << cmd << ": " << r.err;
      EXPECT_TRUE(contains(r.err, where)) << attach << ", " << cmd << ": " << r.err;
      EXPECT_TRUE(contains(r.err, "static turnover angle")) << r.err;
    }
  }
  // The CG moved by the case onto the right main gear's line.
  const std::string text = short_case(helo, "[operation]\ncg_offset_m = [0.0, 1.5, 0.0]\n");
  write_text(dir + "/case.toml", text);
  const CliResult r = run_dicamp("simulate case.toml", dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "case.toml:" + std::to_string(line_of(text, "cg_offset_m")) +
                                  ": operation.cg_offset_m = "))
      << r.err;
  EXPECT_TRUE(contains(r.err, "static turnover angle")) << r.err;
  // The reference aircraft stand.
  for (const char* a : {"configs/aircraft/helo_10t.toml", "configs/aircraft/uav_vtol_500kg.toml"}) {
    write_text(dir + "/case.toml", short_case(source_path(a)));
    EXPECT_EQ(run_dicamp("simulate case.toml", dir).exit_code, 0) << a;
  }
}

// RAO table errors name a line: the header's for a missing column or no rows (before:
// "rao.csv:header: ..."), line 1 of an empty file (before: "rao.csv: empty file"); a value out of
// its range (campaign/config/physical_ranges.hpp) is exit 2 at its row (before: 1e308 m/m ran, and
// diverged at t = 0 in a seaway).
TEST(InputBounds, RaoTableErrorsNameTheirLine) {
  const std::string dir = scratch_dir("bounds_rao");
  const std::string table = slurp(source_path("tests/fuzz/seeds/rao_csv/frigate_3200t.csv"));
  write_text(dir + "/ship.toml", replaced(slurp(kFrigate), "roll_damping_ratio = 0.08\n",
                                          "roll_damping_ratio = 0.08\nrao_file = \"rao.csv\"\n"));
  const std::string helo = source_path("configs/aircraft/helo_10t.toml");
  write_text(dir + "/case.toml", replaced(short_case(helo), kFrigate, dir + "/ship.toml"));
  const std::string header = table.substr(0, table.find('\n', table.find("omega_rad_s")) + 1);
  for (const auto& [text, error] : std::vector<std::pair<std::string, std::string>>{
           {replaced(table, "heave_amp_m_per_m", "heave_amp"),
            "rao.csv:2: missing column heave_amp_m_per_m"},
           {header, "rao.csv:2: no data rows"},
           {"", "rao.csv:1: empty file (no header)"},
           {"# nothing\n\n", "rao.csv:2: no header (only comments and blank lines)"},
           {replaced(table, "0.6,0,0,0.7353", "0.6,0,0,1e308"),
            "rao.csv:5: column 'surge_amp_m_per_m' = 1e+308: must be in [0, 100]"},
           {replaced(table, "0.6,0,0,0.7353,6.0", "0.6,0,0,0.7353,1e308"),
            "rao.csv:5: column 'surge_phase_deg' = 1e+308: must be in [-3600, 3600]"}}) {
    write_text(dir + "/rao.csv", text);
    const CliResult r = run_dicamp("simulate case.toml", dir);
    EXPECT_EQ(r.exit_code, 2) << error << ": " << r.err;
    EXPECT_TRUE(contains(r.err, dir + "/" + error)) << r.err;
  }
}

// ---- time budget ---------------------------------------------------------------------------

TEST(InputBounds, CaseOverItsTimeBudgetIsFailedWithTheReasonAndTheCampaignFinishes) {
  for (const auto& [solver, termination, reason] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"max_wall_s = 0.001", "wall_time", "max_wall_s = 0.001 s"},
           {"max_steps = 20", "max_steps", "max_steps = 20 reached"}}) {
    const std::string dir = scratch_dir("bounds_budget_" + termination);
    write_text(dir + "/c.toml",
               tiny_campaign("budget", 2, 1, 30.0, "[template.solver]\n" + solver + "\n"));
    const Timed t = timed("run c.toml --out out -j 2", dir);
    EXPECT_EQ(t.r.exit_code, 1) << t.r.err;  // failed cases
    EXPECT_LT(t.s, 30.0);
    EXPECT_TRUE(contains(t.r.err, "failed (" + termination + ")")) << t.r.err;
    CampaignStore store(dir + "/out", StoreAccess::read_only);
    const auto c = store.counts();
    EXPECT_EQ(c.failed, 2);
    EXPECT_EQ(c.pending + c.running + c.done, 0);
    for (const auto& row : store.cases()) {
      EXPECT_EQ(row.termination, termination);
      EXPECT_TRUE(contains(row.error, reason)) << row.error;
    }
  }
}

// ---- a result HDF5 cannot build fails its case, not the run --------------------------------

TEST(InputBounds, ResultBuildErrorFailsTheCaseNotTheRun) {
  const std::string dir = scratch_dir("bounds_write");
  // A derived channel named "." makes /turning_points/. which HDF5 refuses: the result cannot be
  // built, which is no disk problem.
  write_text(
      dir + "/c.toml",
      tiny_campaign(
          "write", 2, 1, 1.0,
          "[[campaign.derived]]\nname = \".\"\nterms = { \"gear.nose.oleo.force\" = 1.0 }\n"));
  const CliResult r = run_dicamp("run c.toml --out out -j 1", dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(contains(r.err, "stopped:")) << r.err;  // not the disk-error stop
  EXPECT_TRUE(contains(r.err, "cannot build the result file")) << r.err;
  CampaignStore store(dir + "/out", StoreAccess::read_only);
  EXPECT_EQ(store.counts().failed, 2);
  EXPECT_EQ(store.counts().pending, 0);
  EXPECT_TRUE(
      result_files(dir + "/out").empty());  // no result file (an empty cases/ab/ may remain)
  // A second run has nothing left to do: the campaign is finished.
  const CliResult again = run_dicamp("run c.toml --out out -j 1", dir);
  EXPECT_TRUE(contains(again.out, "0 to run now")) << again.out;
}

// ---- a lost store is rebuilt from the result files -----------------------------------------

int ran_count(const std::string& out) {
  const auto at = out.find("\nran ");
  return at == std::string::npos ? -1 : std::atoi(out.c_str() + at + 5);
}

void remove_store(const std::string& out) {
  for (const char* f : {"campaign.sqlite", "campaign.sqlite-wal", "campaign.sqlite-shm"})
    fs::remove(out + "/" + f);
}

TEST(InputBounds, LostStoreIsRebuiltFromTheResultFiles) {
  const std::string dir = scratch_dir("bounds_rebuild");
  write_text(dir + "/c.toml", tiny_campaign("rebuild", 3, 1, 1.0));
  const CliResult first = run_dicamp("run c.toml --out out -j 2", dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto files = result_files(dir + "/out");
  ASSERT_EQ(files.size(), 3u);
  std::map<std::string, std::string> sums;
  for (const auto& f : files) sums[f] = dicamp::campaign::file_checksum(dir + "/out/cases/" + f);

  // Store deleted after a complete run: every result adopted, nothing run.
  remove_store(dir + "/out");
  const CliResult second = run_dicamp("run c.toml --out out -j 2", dir);
  EXPECT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(ran_count(second.out), 0) << second.out;
  EXPECT_TRUE(contains(second.out, "3 result files not in the store adopted")) << second.out;
  for (const auto& f : files)
    EXPECT_EQ(dicamp::campaign::file_checksum(dir + "/out/cases/" + f), sums[f]) << f;
  {
    CampaignStore store(dir + "/out", StoreAccess::read_only);
    EXPECT_EQ(store.counts().done, 3);
  }

  // A truncated file and a file of another case under its name: only those two run again.
  fs::resize_file(dir + "/out/cases/" + files[0],
                  fs::file_size(dir + "/out/cases/" + files[0]) / 2);
  fs::copy_file(dir + "/out/cases/" + files[2], dir + "/out/cases/" + files[1],
                fs::copy_options::overwrite_existing);
  remove_store(dir + "/out");
  const CliResult third = run_dicamp("run c.toml --out out -j 2", dir);
  EXPECT_EQ(third.exit_code, 0) << third.err;
  EXPECT_EQ(ran_count(third.out), 2) << third.out;
  EXPECT_TRUE(
      contains(third.out, "cases/" + files[1] + " not adopted: written for another case id"))
      << third.out;
  EXPECT_TRUE(contains(third.out, "cases/" + files[0] + " not adopted: ")) << third.out;
  EXPECT_TRUE(contains(third.out, "bytes after the seal, which records")) << third.out;
  EXPECT_TRUE(contains(third.out, "(truncated or extended); the case runs again")) << third.out;
  EXPECT_EQ(dicamp::campaign::file_checksum(dir + "/out/cases/" + files[2]), sums[files[2]]);
  for (const auto& f : files) EXPECT_TRUE(fs::exists(dir + "/out/cases/" + f));
}

// A finished one-case campaign whose /summary/termination (stored verbatim) has one character
// changed in place, and whose store is then lost; with `reseal`, the file is sealed again by an
// independent FNV-1a of the seal's documented form. Returns the next run.
CliResult rerun_after_changing_the_termination(const std::string& name, bool reseal) {
  const std::string dir = scratch_dir("bounds_" + name);
  write_text(dir + "/c.toml", tiny_campaign(name, 1, 1, 1.0));
  EXPECT_EQ(run_dicamp("run c.toml --out out -j 1", dir).exit_code, 0);
  const std::string f = dir + "/out/cases/" + result_files(dir + "/out").at(0);
  std::string bytes = slurp(f);
  const auto at = bytes.find("completed");
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return CliResult{-1, "", "no 'completed' in the result file"};
  EXPECT_EQ(bytes.find("completed", at + 1), std::string::npos);
  bytes[at + 8] = 'x';
  if (reseal) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t i = 512; i < bytes.size(); ++i)
      h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ULL;
    char seal[512] = {};
    std::snprintf(seal, sizeof seal, "dicamp-seal 1 fnv1a64:%016llx bytes:%llu\n",
                  static_cast<unsigned long long>(h),
                  static_cast<unsigned long long>(bytes.size() - 512));
    bytes.replace(0, 512, seal, 512);
  }
  std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
  remove_store(dir + "/out");
  return run_dicamp("run c.toml --out out -j 1", dir);
}

// A changed byte in a dataset: the seal catches it before HDF5 reads the file.
TEST(InputBounds, DamagedResultValuesAreNotAdopted) {
  const CliResult r = rerun_after_changing_the_termination("flip", false);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ran_count(r.out), 1) << r.out;
  EXPECT_TRUE(contains(r.out, "not adopted: its bytes fail the seal's checksum (damaged)"))
      << r.out;
}

// Beneath the seal, the content digest: the same damage under a valid seal is still not adopted.
TEST(InputBounds, ResealedDamagedResultIsNotAdopted) {
  const CliResult r = rerun_after_changing_the_termination("reseal", true);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ran_count(r.out), 1) << r.out;
  EXPECT_TRUE(contains(r.out, "not adopted: its content fails its digest")) << r.out;
}

}  // namespace
