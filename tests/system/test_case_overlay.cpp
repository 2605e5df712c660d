// A planned case reaches the solver as parameters read over the campaign's files as parsed once
// (issue 14: read_planned_case, toml_overlay.hpp), not as text the planner wrote and the run
// parses again. The text stays as the record its results carry (/case/toml and the resolved
// aircraft and ship files); read as a case file of its own, that record must give the same
// parameters: the two ways from a level to a value cannot disagree unnoticed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

using namespace dicamp::test;
using namespace dicamp::campaign;

namespace {

// Levels and phases over all three files, set and scale, whole values and one element.
std::string campaign(const std::string& dir) {
  const std::string c = tiny_campaign(
      "overlay", 2, 1, 1.0,
      "[[phase]]\nname = \"a\"\ntime_s = 1.0\n"
      "[[phase]]\nname = \"b\"\ntime_s = 3.0\nscale = { \"ship_file.hull.gm_m\" = 1.25 }\n"
      "[[axis]]\nname = \"pre\"\n"
      "[[axis.levels]]\nname = \"low\"\np = 0.5\n"
      "set = { \"aircraft_file.station[0].oleo.precharge_pressure_pa\" = 1.8e6, "
      "\"operation.cg_offset_m\" = [0.1, 0.0, 0.0] }\n"
      "[[axis.levels]]\nname = \"high\"\np = 0.5\n"
      "scale = { \"aircraft_file.station[1].oleo.precharge_pressure_pa\" = 1.1 }\n"
      "set = { \"wind.offset_deg\" = 30.0 }\n");
  write_text(dir + "/c.toml", c);
  return dir + "/c.toml";
}

std::string canonical(ParameterLog log) {
  for (const char* k : {"case.aircraft", "case.ship"}) log.erase(k);  // file names, not values
  return log.canonical_text();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST(CaseOverlay, TheRunReadsTheCaseWithoutItsText) {
  const std::string dir = scratch_dir("overlay_no_text");
  CampaignPlan p = plan_campaign(campaign(dir));
  ASSERT_EQ(p.cases.size(), 8u);  // 2 headings x 2 levels x 2 phases
  for (PlannedCase& c : p.cases) {
    const std::string before = read_planned_case(p, c).parameters.canonical_text();
    c.case_text = "this is not TOML [";  // the run never parses it
    EXPECT_EQ(read_planned_case(p, c).parameters.canonical_text(), before) << c.id;
  }
}

TEST(CaseOverlay, TheRecordTextReadsBackToTheCasesParameters) {
  const std::string dir = scratch_dir("overlay_record");
  const CampaignPlan p = plan_campaign(campaign(dir));
  ASSERT_EQ(p.cases.size(), 8u);
  int with_aircraft = 0, with_ship = 0;
  for (const PlannedCase& c : p.cases) {
    // The record as a case file of its own: its resolved files where it names them.
    std::string text = c.case_text;
    if (c.aircraft_text >= 0) {
      write_text(dir + "/air_" + c.id + ".toml",
                 p.resolved_files[static_cast<std::size_t>(c.aircraft_text)]);
      text = replaced(text, "@dicamp:resolved-aircraft@", "air_" + c.id + ".toml");
      ++with_aircraft;
    }
    if (c.ship_text >= 0) {
      write_text(dir + "/ship_" + c.id + ".toml",
                 p.resolved_files[static_cast<std::size_t>(c.ship_text)]);
      text = replaced(text, "@dicamp:resolved-ship@", "ship_" + c.id + ".toml");
      ++with_ship;
    }
    ParameterLog log;
    const TomlDocument doc =
        TomlDocument::parse_string(text, dir + "/record.toml", LogTarget{&log, {}});
    const TomlTableReader root = doc.root();
    (void)read_case(root);
    root.finish();
    EXPECT_EQ(canonical(log), canonical(read_planned_case(p, c).parameters)) << c.id;
  }
  EXPECT_EQ(with_aircraft, 8);  // every case: a level sets each one's aircraft file
  EXPECT_EQ(with_ship, 4);      // phase b's cases
}
