// plan_campaign and the plan's public helpers; the planner itself is in planner.hpp
// (plan_read.cpp, plan_axes.cpp, plan_expand.cpp, plan_validate.cpp, plan_overrides.cpp).
#include "campaign/plan/campaign_plan.hpp"

#include <charconv>

#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

double CampaignPlan::simulated_s() const {
  double s = 0.0;
  for (const auto& c : cases) s += c.duration_s + c.ramp_s;
  return s;
}

CampaignPlan plan_campaign(const std::string& path, const PlanOptions& options) {
  try {
    return plan_detail::Planner(path, options).run();
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
}

Shard parse_shard(const std::string& spec) {
  Shard s;
  const auto slash = spec.find('/');
  auto number = [&](std::string_view t, std::uint64_t& v) {
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size() && !t.empty();
  };
  const std::string_view sv(spec);
  if (slash == std::string::npos || !number(sv.substr(0, slash), s.index) ||
      !number(sv.substr(slash + 1), s.count) || s.count < 1 || s.count > 100000 ||
      s.index >= s.count)
    throw InputError("--shard " + spec +
                     ": expected I/N with 0 <= I < N <= 100000 (e.g. $SLURM_ARRAY_TASK_ID/8)");
  return s;
}

CampaignPlan shard_of(const CampaignPlan& plan, const Shard& shard) {
  CampaignPlan p = plan;
  p.cases.clear();
  for (const PlannedCase& c : plan.cases)
    if (fnv1a64(c.id) % shard.count == shard.index) p.cases.push_back(c);
  p.shard = shard.text();
  return p;
}

CaseSpec read_planned_case(const CampaignPlan& plan, const PlannedCase& c) {
  const plan_detail::PlanSource& src = *plan.source;
  const plan_detail::CaseOverlays k =
      plan_detail::overlays_of(src.path, src.phases, src.axes, c.chosen, c.phase);
  // The name and the wave seed the planner gave the case (its record's [case] has them).
  const OverlayOrigin planner{plan.path, 0, "the planner's"};
  k.cas->set_owned({{"case"}, {"name"}},
                   std::make_unique<toml::value<std::string>>(plan.name + "/" + c.id), planner);
  k.cas->set_owned(
      {{"case"}, {"seed"}},
      std::make_unique<toml::value<std::int64_t>>(static_cast<std::int64_t>(c.wave_seed)), planner);
  ParameterLog log;
  const TomlDocument doc = TomlDocument::view({src.raw, src.template_table}, plan.case_virtual_path,
                                              LogTarget{&log, {}}, k.cas);
  const TomlTableReader root = doc.root();
  CaseSpec spec = read_case(root, ResolvedFiles{k.air, k.ship, nullptr});
  root.finish();
  // The planner's id is the parameters it read; read again here they must give it back, or a
  // file the case reads (an RAO table, a measured record) changed since the campaign was planned.
  if (const std::string id = plan_detail::hex16(
          case_identity(log, plan.seed, record_length_identity(plan.record_length)));
      id != c.id)
    throw InputError(plan.path + ": case " + c.id +
                     ": its input files changed since the campaign "
                     "was planned (its parameters now hash to " +
                     id + "); run the campaign again");
  spec.parameters = std::move(log);
  return spec;
}

std::uint64_t case_identity(ParameterLog log, std::uint64_t campaign_seed,
                            const std::string& record_length) {
  for (const char* key : {"case.name", "case.seed", "case.aircraft", "case.ship"}) log.erase(key);
  return fnv1a64("seed=" + std::to_string(campaign_seed) + "\nmodel_revision=" +
                     std::to_string(core::kModelRevision) + "\n" + record_length,
                 fnv1a64(log.canonical_text()));
}

std::uint64_t derive_wave_seed(std::uint64_t campaign_seed, std::uint64_t id) {
  std::uint64_t z = campaign_seed ^ (id * 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return z >> 2;
}

}  // namespace dicamp::campaign
