// A campaign case's identity is its parameters as read (issue 14, README "Identity and
// determinism"): the planner reads every combination, the reader logs every value it returns
// (defaults included, read files by content), and the id hashes that canonical dump. Before,
// the id hashed the case's TOML text: the same case spelt two ways was two cases, and an RAO
// table edited under a campaign kept its ids, so a resume reported the old table's results as
// done.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "campaign/plan/campaign_plan.hpp"
#include "core/error.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
using dicamp::campaign::CampaignPlan;
using dicamp::campaign::plan_campaign;

namespace {

std::set<std::string> ids_of(const CampaignPlan& p) {
  std::set<std::string> out;
  for (const auto& c : p.cases) out.insert(c.id);
  return out;
}

// The two campaign texts written to dir as a.toml and b.toml, each planned.
std::pair<CampaignPlan, CampaignPlan> plan_both(const std::string& dir, const std::string& a,
                                                const std::string& b) {
  write_text(dir + "/a.toml", a);
  write_text(dir + "/b.toml", b);
  return {plan_campaign(dir + "/a.toml"), plan_campaign(dir + "/b.toml")};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A frigate with a measured RAO table beside it, in `dir`, and a two-heading campaign on it.
std::string campaign_on_rao_ship(const std::string& dir) {
  fs::create_directories(dir + "/ships");
  fs::create_directories(dir + "/rao");
  fs::copy_file(source_path("tests/fuzz/seeds/ship/frigate_with_rao_table.toml"),
                dir + "/ships/frigate.toml", fs::copy_options::overwrite_existing);
  fs::copy_file(source_path("tests/fuzz/seeds/rao_csv/frigate_3200t.csv"),
                dir + "/rao/frigate_3200t.csv", fs::copy_options::overwrite_existing);
  const std::string c =
      replaced(tiny_campaign("rao_identity", 2, 1, 2.0),
               source_path("configs/ships/frigate_3200t.toml"), dir + "/ships/frigate.toml");
  write_text(dir + "/c.toml", c);
  return dir + "/c.toml";
}

// One RAO value changed (and the file's size with it).
void edit_rao_table(const std::string& dir) {
  const std::string path = dir + "/rao/frigate_3200t.csv";
  write_text(path, replaced(slurp(path), "2.8557", "2.95570"));
}

}  // namespace

// Written as "3" or "3.0", with a comment, with a key spelt out at its default value: the same
// parameters, the same cases. Before: other text, other ids.
TEST(CaseIdentity, SpellingDoesNotChangeTheIds) {
  const std::string dir = scratch_dir("identity_spelling");
  const std::string base = tiny_campaign("spelling", 3, 2);
  std::string other = replaced(base, "ramp_s = 3.0", "ramp_s = 3   # seconds");
  other = replaced(other, "heading_deg = 0.0", "heading_deg = 0");
  // binning's default.
  other = replaced(other, "[template.wind]", "binning = \"equal_energy\"\n[template.wind]");
  const auto [a, b] = plan_both(dir, base, other);
  ASSERT_EQ(a.cases.size(), 6u);
  EXPECT_EQ(ids_of(a), ids_of(b));
}

// A table left out is its defaults: the same case as the table written out empty or at its
// defaults. Before: an absent table logged nothing, a present one its defaults, so the two were
// other ids (and other wave seeds) for the same physics.
TEST(CaseIdentity, AnAbsentTableIsTheSameCaseAsOneAtItsDefaults) {
  const std::string dir = scratch_dir("identity_absent_table");
  const std::string base = tiny_campaign("absent", 2, 1);
  const std::string other = replaced(base, "[template.wind]",
                                     "[template.operation]\n[template.securing]\n"
                                     "[template.solver]\nintegrator = \"dopri54\"\n"
                                     "[template.output]\n[template.wind]");
  ASSERT_NE(base, other);
  const auto [a, b] = plan_both(dir, base, other);
  ASSERT_EQ(a.cases.size(), 2u);
  EXPECT_EQ(ids_of(a), ids_of(b));
}

// A level that sets a ship value to the file's own value is the base case; one that changes it
// is another case. Before: any resolved ship text was another case.
TEST(CaseIdentity, ALevelThatChangesNothingIsTheSameCase) {
  const std::string dir = scratch_dir("identity_same_value");
  const std::string c = tiny_campaign(
      "same_value", 1, 1, 1.0,
      "[[axis]]\nname = \"gm\"\n"
      "[[axis.levels]]\nname = \"file\"\np = 0.25\n"
      "[[axis.levels]]\nname = \"as_file\"\np = 0.25\nset = { \"ship_file.hull.gm_m\" = 1.1 }\n"
      "[[axis.levels]]\nname = \"lower\"\np = 0.5\nset = { \"ship_file.hull.gm_m\" = 0.9 }\n");
  write_text(dir + "/c.toml", c);
  ASSERT_NE(slurp(source_path("configs/ships/frigate_3200t.toml")).find("gm_m = 1.1"),
            std::string::npos);  // the file's own value
  const CampaignPlan p = plan_campaign(dir + "/c.toml");
  EXPECT_EQ(p.combinations, 3u);
  ASSERT_EQ(p.cases.size(), 2u);
  double w_max = 0.0;
  for (const auto& k : p.cases) w_max = std::max(w_max, k.weight);
  EXPECT_DOUBLE_EQ(w_max, 0.5);  // file + as_file
}

// The dump holds every value read, defaults of absent keys included, under the override
// prefixes, and a read file by its content.
TEST(CaseIdentity, ParametersHoldDefaultsAndFilesByContent) {
  const std::string dir = scratch_dir("identity_dump");
  const CampaignPlan p = plan_campaign(campaign_on_rao_ship(dir));
  const auto spec = dicamp::campaign::read_planned_case(p, p.cases.front());
  const auto& e = spec.parameters.entries();
  ASSERT_TRUE(e.count("motion.components"));
  EXPECT_EQ(e.at("motion.components").integer_value, 10);  // as set
  ASSERT_TRUE(e.count("motion.binning"));                  // not in the file: its default
  EXPECT_EQ(e.at("motion.binning").text_value, "equal_energy");
  EXPECT_TRUE(e.count("aircraft_file.aircraft.mass_kg"));
  ASSERT_TRUE(e.count("ship_file.hull.gm_m"));
  EXPECT_EQ(e.at("ship_file.hull.gm_m").number_value, 1.1);
  ASSERT_TRUE(e.count("ship_file.hull.rao_file"));
  EXPECT_EQ(e.at("ship_file.hull.rao_file").text_value.rfind("fnv1a64:", 0), 0u);
}

// An RAO table edited after the plan: the case read for the run no longer hashes to its id,
// and says so, instead of running other inputs under the planned id.
TEST(CaseIdentity, AFileChangedAfterThePlanFailsTheCase) {
  const std::string dir = scratch_dir("identity_changed_file");
  const CampaignPlan p = plan_campaign(campaign_on_rao_ship(dir));
  edit_rao_table(dir);
  try {
    (void)dicamp::campaign::read_planned_case(p, p.cases.front());
    FAIL() << "the changed RAO table went unnoticed";
  } catch (const dicamp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("input files changed since the campaign was planned"),
              std::string::npos)
        << e.what();
  }
}

// Edited between two runs: the resume runs its cases again. Before: "2 already known", and the
// old table's results stood for the new one.
TEST(CaseIdentity, AnEditedRaoTableIsRunAgainOnResume) {
  const std::string dir = scratch_dir("identity_resume");
  const std::string c = campaign_on_rao_ship(dir);
  const auto first = run_dicamp("run '" + c + "' --out '" + dir + "/out' --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  edit_rao_table(dir);
  const auto second = run_dicamp("run '" + c + "' --out '" + dir + "/out' --jobs 2");
  ASSERT_EQ(second.exit_code, 0) << second.out << second.err;
  EXPECT_NE(second.out.find("2 new or changed since the last run, 0 already known"),
            std::string::npos)
      << second.out;
}
