// Rules over several keys (issue 14: "validate() keeps only the rules that involve several
// fields and names the field, so the error lands on that field's line"): each is refused at
// the line of the key to change, in the file that has it, with exit code 2. Before, these came
// from validate() reported at a fixed key: a tire's max_deflection_m or stage start at its
// radius_m line, h_max_s under h_min_s at [solver]'s rel_tol, an omega range at the
// [motion] heading_deg, an operation's servicing or mass at its mass_kg or the [aircraft] table.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

using namespace dicamp::test;

namespace {

const std::string kHelo = slurp(source_path("configs/aircraft/helo_10t.toml"));

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

int line_of(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// The reference SS5 probe case on `aircraft`, with `extra` tables appended.
std::string case_on(const std::string& aircraft, const std::string& extra) {
  std::string c = slurp(source_path("configs/cases/ss5_probe.toml"));
  // append: GCC 12 -Wrestrict false positive on operator+ of a literal and a string.
  c = replaced(c, "\"../aircraft/helo_10t.toml\"", std::string("\"").append(aircraft).append("\""));
  c = replaced(
      c, "\"../ships/frigate_3200t.toml\"",
      std::string("\"").append(source_path("configs/ships/frigate_3200t.toml")).append("\""));
  return c + extra;
}

struct Relation {
  const char* what;
  std::string air_from, air_to;    // an edit of the aircraft file ("" none)
  std::string case_from, case_to;  // an edit of the case file ("" none)
  std::string extra;               // tables appended to the case file
  bool in_case;                    // the error's file
  std::string at;                  // the text of the line the error names
  std::string message;             // after "file:line: "
};

}  // namespace

TEST(RelationRules, EachIsRefusedAtTheLineOfTheKeyToChange) {
  const std::vector<Relation> all{
      {"tire deflection over radius", "max_deflection_m = 0.10", "max_deflection_m = 0.30", "", "",
       "", false, "max_deflection_m = 0.30",
       "station[0].tire.max_deflection_m = 0.3: must be < radius_m = 0.28"},
      {"first tire stage not at 0", "start_m = 0.0\nk1_n_m = 5.0e5",
       "start_m = 0.01\nk1_n_m = 5.0e5", "", "", "", false, "start_m = 0.01",
       "station[0].tire.stiffness_stage[0].start_m = 0.01: must be 0"},
      {"tire stage starts not increasing", "k3_n_m3 = 1.0e8 ",
       "k3_n_m3 = 1.0e8\n[[station.tire.stiffness_stage]]\nstart_m = 0.0\nk1_n_m = 9.0e5\n", "", "",
       "", false, "start_m = 0.0\nk1_n_m = 9.0e5",
       "station[0].tire.stiffness_stage[1].start_m = 0: must be > the previous stage's start_m = "
       "0"},
      {"tire stiffness negative", "k3_n_m3 = 1.0e8 ", "k3_n_m3 = -1.0e11 ", "", "", "", false,
       "k3_n_m3 = -1.0e11", "station[0].tire.stiffness_stage[0].k3_n_m3 = -1e+11: the stiffness"},
      {"inertia not positive definite", "ixz_kg_m2 = 3000.0", "ixz_kg_m2 = 30000.0", "", "", "",
       false, "ixz_kg_m2 = 30000.0",
       "aircraft.inertia.ixz_kg_m2 = 30000: makes the inertia tensor not positive definite"},
      {"unsprung masses over half the mass", "mass_kg = 10000.0", "mass_kg = 300.0", "", "", "",
       false, "mass_kg = 300.0",
       "aircraft.mass_kg = 300: must be more than twice the unsprung masses (190 kg)"},
      {"h_max_s under h_min_s", "", "", "", "", "\n[solver]\nh_min_s = 0.01\nh_max_s = 0.001\n",
       true, "h_max_s = 0.001", "solver.h_max_s = 0.001: must be >= h_min_s = 0.01"},
      {"omega range reversed", "", "", "speed_kn = 15.0",
       "speed_kn = 15.0\nomega_min_rad_s = 2.0\nomega_max_rad_s = 1.0", "", true,
       "omega_min_rad_s = 2.0", "motion.omega_min_rad_s = 2: must be < omega_max_rad_s = 1"},
      {"oleo servicing under the atmosphere", "precharge_pressure_pa = 1.954e6",
       "precharge_pressure_pa = 1.5e5", "position = \"dla\"",
       "position = \"dla\"\noleo_servicing = 0.5", "", true, "oleo_servicing = 0.5",
       "operation.oleo_servicing = 0.5: makes station 'nose': precharge_pressure_pa = 75000: must "
       "be > atmospheric_pressure_pa"},
      {"operation mass under twice the unsprung masses", "", "", "position = \"dla\"",
       "position = \"dla\"\nmass_kg = 300.0", "", true, "mass_kg = 300.0",
       "operation.mass_kg = 300: must be more than twice the unsprung masses (190 kg)"},
  };
  for (const Relation& r : all) {
    const std::string dir = scratch_dir("relation_rules");
    const std::string air = r.air_from.empty() ? kHelo : replaced(kHelo, r.air_from, r.air_to);
    write_text(dir + "/aircraft.toml", air);
    std::string cas = case_on(dir + "/aircraft.toml", r.extra);
    if (!r.case_from.empty()) cas = replaced(cas, r.case_from, r.case_to);
    write_text(dir + "/case.toml", cas);
    // The case file is named as given on the command line; the aircraft file as the case names it.
    const std::string where = r.in_case
                                  ? "case.toml:" + std::to_string(line_of(cas, r.at))
                                  : dir + "/aircraft.toml:" + std::to_string(line_of(air, r.at));
    const CliResult res = run_dicamp("simulate case.toml --duration-s 1", dir);
    EXPECT_EQ(res.exit_code, 2) << r.what << ": " << res.err;
    EXPECT_NE(res.err.find(where + ": " + r.message), std::string::npos)
        << r.what << ": expected " << where << ": " << r.message << "\ngot: " << res.err;
  }
}

// The same rule over two flags of `dicamp seaway`: named at the flag. Before: "seaway: omega
// range [2, 1]: must be 0 <= min < max", naming no flag.
TEST(RelationRules, OverFlagsIsRefusedAtTheFlagToChange) {
  const CliResult res =
      run_dicamp("seaway --sea-state 5 --omega-min-rad-s 2 --omega-max-rad-s 1 --stats");
  EXPECT_EQ(res.exit_code, 2) << res.err;
  EXPECT_NE(res.err.find("--omega-min-rad-s 2: must be < omega_max_rad_s = 1"), std::string::npos)
      << res.err;
}
