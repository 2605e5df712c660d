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
#include "tests/system/record_support.hpp"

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
    with_aircraft += c.aircraft_text >= 0;
    with_ship += c.ship_text >= 0;
    const ParameterLog log = record_parameters(p, c, dir);
    EXPECT_EQ(canonical(log), canonical(read_planned_case(p, c).parameters)) << c.id;
  }
  EXPECT_EQ(with_aircraft, 8);  // every case: a level sets each one's aircraft file
  EXPECT_EQ(with_ship, 4);      // phase b's cases
}
