// The settle shared between the cases of one configuration (core/settle_cache.hpp,
// campaign/run/shared_settle.hpp): a case settled through the cache starts and runs bit for bit
// as a fresh one, and a case of another configuration never gets another's start.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/shared_settle.hpp"

namespace fs = std::filesystem;
using namespace dicamp;
using campaign::CaseSpec;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

// Probe-secured cases at two headings x two probe preloads, 2 s ramp + 1 s each, at the
// reference campaign's solver settings. `wind` false: no wind and no ship speed, so no air
// moves over the deck at either heading; true: the sea state's wind from the waves' heading.
campaign::CampaignPlan write_and_plan(bool wind) {
  const fs::path dir = fs::temp_directory_path() /
                       ("dicamp-settle-" + std::to_string(getpid()) + (wind ? "-wind" : ""));
  fs::create_directories(dir);
  const std::string path = (dir / "settle.toml").string();
  std::ofstream(path) << "[campaign]\nname = \"settle\"\nseed = 7\n"
                         "fatigue_channels = \"probe.radial\"\n[template.case]\naircraft = \""
                      << kRoot << "/configs/aircraft/helo_10t.toml\"\nship = \"" << kRoot
                      << "/configs/ships/frigate_3200t.toml\"\nduration_s = 1.0\nramp_s = 2.0\n"
                         "[template.operation]\nbrakes = \"on\"\nposition = \"dla\"\n"
                         "[template.securing]\nprobe = \"engaged\"\nprobe_preload_n = 5000.0\n"
                      << (wind ? "[template.wind]\noffset_deg = 0.0\n"
                               : "[template.wind]\nspeed_kn = 0.0\n")
                      << "[template.motion]\nkind = \"seaway\"\nsea_state = \"5\"\n"
                         "heading_deg = 0.0\nspeed_kn = 0.0\ncomponents = 50\n"
                         "[template.solver]\nstation_model = \"massless\"\n"
                         "integrator = \"dopri54\"\nrel_tol = 1e-4\nabs_tol = 1e-6\n"
                         "[[axis]]\nname = \"heading\"\nkey = \"motion.heading_deg\"\n"
                         "values = [0, 60]\np = [0.5, 0.5]\n"
                         "[[axis]]\nname = \"preload\"\n[[axis.levels]]\nname = \"p5000\"\n"
                         "p = 0.5\n[[axis.levels]]\nname = \"p6000\"\np = 0.5\n"
                         "set = { \"securing.probe_preload_n\" = 6000.0 }\n";
  campaign::CampaignPlan plan = campaign::plan_campaign(path, {.validate = false});
  fs::remove_all(dir);
  return plan;
}

// The planned case at this heading and preload.
CaseSpec planned(const campaign::CampaignPlan& plan, double heading_deg, double preload_n) {
  for (const auto& c : plan.cases) {
    CaseSpec spec = campaign::read_planned_case(plan, c);
    if (std::abs(spec.motion.seaway.heading_rad - heading_deg * M_PI / 180.0) < 1e-12 &&
        spec.sim.probe.preload_n == preload_n)
      return spec;
  }
  ADD_FAILURE() << "no case at " << heading_deg << " deg, " << preload_n << " N";
  return {};
}

bool same_bits(const core::State& a, const core::State& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * core::State::SizeAtCompileTime) == 0;
}

struct Outcome {
  core::State start, end;
  std::vector<core::ChannelStats> stats;
};

// initial_state() and the run from it, settled on its own or through `cache` with `key` (empty:
// the case's own configuration key).
Outcome run(const CaseSpec& spec, std::shared_ptr<core::SettleCache> cache = nullptr,
            const std::string& key = {}) {
  campaign::PreparedCase pc = campaign::prepare_case(spec);
  if (cache && key.empty()) campaign::share_settle(spec, *pc.simulation, cache);
  if (cache && !key.empty()) pc.simulation->use_settle_cache(cache, key);
  Outcome o;
  o.start = pc.simulation->initial_state();
  const core::SimulationSummary s = pc.simulation->run_from(o.start, nullptr);
  EXPECT_TRUE(s.completed()) << s.integration.reason;
  o.end = s.final_state;
  o.stats = s.stats;
  return o;
}

void expect_same(const Outcome& a, const Outcome& b) {
  EXPECT_TRUE(same_bits(a.start, b.start));
  EXPECT_TRUE(same_bits(a.end, b.end));
  ASSERT_EQ(a.stats.size(), b.stats.size());
  for (std::size_t i = 0; i < a.stats.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.stats[i].max, &b.stats[i].max, sizeof(double)), 0) << i;
    EXPECT_EQ(std::memcmp(&a.stats[i].min, &b.stats[i].min, sizeof(double)), 0) << i;
  }
}

}  // namespace

// `spec` with one logged parameter changed in its log (the key's view) as the reader would.
CaseSpec with_logged(CaseSpec spec, const std::string& key, double value) {
  EXPECT_TRUE(spec.parameters.entries().contains(key)) << key;
  campaign::LoggedValue v;
  v.kind = campaign::LoggedValue::number;
  v.number_value = value;
  spec.parameters.add(key, v);
  return spec;
}

TEST(SettleCache, SharedStartIsBitIdenticalToAFreshOne) {
  const campaign::CampaignPlan plan = write_and_plan(false);
  const CaseSpec a = planned(plan, 0.0, 5000.0);
  CaseSpec longer = a;  // the same case run longer (a record extended): its settle is a's
  longer.sim.duration_s = 2.0;
  longer = with_logged(longer, "case.duration_s", 2.0);
  const Outcome fresh_a = run(a), fresh_longer = run(longer);
  auto cache = std::make_shared<core::SettleCache>();
  expect_same(run(a, cache), fresh_a);
  EXPECT_EQ(cache->misses(), 1);
  expect_same(run(longer, cache), fresh_longer);
  expect_same(run(a, cache), fresh_a);
  EXPECT_EQ(cache->hits(), 2);
  EXPECT_EQ(cache->size(), 1u);
  // The other order (a resume, another thread first): the same results again.
  auto other = std::make_shared<core::SettleCache>();
  expect_same(run(longer, other), fresh_longer);
  expect_same(run(a, other), fresh_a);
  EXPECT_EQ(other->hits(), 1);
}

TEST(SettleCache, AnotherSeawayDoesNotShareTheStart) {
  // No air over the deck, the same configuration, another heading and seed: behind the ramp the
  // ship's pose at t = 0 is zero, but zeros of the seaway's signs (0 x q), which the key holds.
  const campaign::CampaignPlan plan = write_and_plan(false);
  const CaseSpec head = planned(plan, 0.0, 5000.0), bow = planned(plan, 60.0, 5000.0);
  EXPECT_EQ(campaign::settle_configuration_key(head.parameters),
            campaign::settle_configuration_key(bow.parameters));
  auto cache = std::make_shared<core::SettleCache>();
  expect_same(run(head, cache), run(head));
  expect_same(run(bow, cache), run(bow));
  EXPECT_EQ(cache->hits() + cache->misses(), 2);
}

TEST(SettleCache, AnotherConfigurationDoesNotReuseTheStart) {
  const campaign::CampaignPlan plan = write_and_plan(false);
  const CaseSpec a = planned(plan, 0.0, 5000.0);
  CaseSpec b = a;  // the same seaway, another probe preload
  b.sim.probe.preload_n = 6000.0;
  b = with_logged(b, "securing.probe_preload_n", 6000.0);
  const std::string key_a = campaign::settle_configuration_key(a.parameters);
  EXPECT_NE(key_a, campaign::settle_configuration_key(b.parameters));
  auto cache = std::make_shared<core::SettleCache>();
  (void)run(a, cache);
  const Outcome shared_b = run(b, cache);
  EXPECT_EQ(cache->hits(), 0);
  EXPECT_EQ(cache->misses(), 2);
  const Outcome fresh_b = run(b);
  expect_same(shared_b, fresh_b);
  // Fault injection: b handed a's key takes a's start, and the comparison above catches it.
  const Outcome wrong_b = run(b, cache, key_a);
  EXPECT_EQ(cache->hits(), 1);
  EXPECT_FALSE(same_bits(wrong_b.start, fresh_b.start));
}

TEST(SettleCache, WindOverTheDeckIsPartOfTheKey) {
  // [wind] is not in the configuration key (it reaches the settle only as the air velocity,
  // which the simulation adds): the drag on the still deck makes another start.
  const campaign::CampaignPlan plan = write_and_plan(true);
  const CaseSpec a = planned(plan, 0.0, 5000.0);
  CaseSpec calm = a;
  calm.sim.wind.speed_m_s = 0.0;
  calm = with_logged(calm, "wind.speed_kn", 0.0);
  EXPECT_EQ(campaign::settle_configuration_key(a.parameters),
            campaign::settle_configuration_key(calm.parameters));
  auto cache = std::make_shared<core::SettleCache>();
  (void)run(a, cache);
  const Outcome shared_calm = run(calm, cache);
  EXPECT_EQ(cache->hits(), 0);
  const Outcome fresh_calm = run(calm);
  expect_same(shared_calm, fresh_calm);
  EXPECT_FALSE(same_bits(run(a).start, fresh_calm.start));
}
