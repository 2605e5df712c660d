#include "campaign/run/case_record.hpp"

#include <optional>

#include "campaign/config/case_config.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::run_detail {
namespace {

using result_schema::CaseParameter;
using result_schema::ResultCase;

std::string format_hs(double hs) { return "Hs " + core::fixed_text(hs, 2) + " m"; }

// The sea state a case is grouped by in post's polars and envelopes, its heading and ship speed:
// from its parameters as read (a seaway's [motion] keys; none for other motions).
void operating_point(const ParameterLog& log, ResultCase& rc) {
  const auto& e = log.entries();
  const auto find = [&e](std::string_view key) {
    const auto it = e.find(key);
    return it == e.end() ? nullptr : &it->second;
  };
  rc.sea_state.clear();
  if (const LoggedValue* v = find("motion.sea_state"))
    rc.sea_state = v->text_value;
  else if (const LoggedValue* h = find("motion.hs_m"))
    rc.sea_state = format_hs(h->number_value);
  const auto number = [&](std::string_view key) {
    const LoggedValue* v = find(key);
    if (!v) return 0.0;
    return v->kind == LoggedValue::integer ? static_cast<double>(v->integer_value)
                                           : v->number_value;
  };
  rc.heading_deg = number("motion.heading_deg");
  rc.speed_kn = number("motion.speed_kn");
  if (rc.sea_state.empty()) rc.sea_state.assign(1, '-');
}

// The case's parameters as its reader read them (defaults included), by dotted key.
std::vector<CaseParameter> parameters_of(const ParameterLog& log) {
  std::vector<CaseParameter> out;
  out.reserve(log.entries().size());
  for (const auto& [key, v] : log.entries()) {
    CaseParameter p;
    p.key = key;
    switch (v.kind) {
      case LoggedValue::integer:
        p.kind = CaseParameter::integer;
        p.integer_value = v.integer_value;
        break;
      case LoggedValue::number:
        p.kind = CaseParameter::number;
        p.number_value = v.number_value;
        break;
      case LoggedValue::string:
      case LoggedValue::literal:
        p.kind = CaseParameter::text;
        p.text_value = v.text_value;
        break;
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

ResultCase case_record(const CampaignPlan& plan, const PlannedCase& c, const CaseSpec& spec) {
  ResultCase rc;
  rc.id = c.id;
  rc.wave_seed = c.wave_seed;
  rc.weight = c.weight;
  rc.exposure_s_per_cycle = c.exposure_s_per_cycle;
  rc.phases = c.phases;
  for (std::size_t a = 0; a < c.levels.size(); ++a)
    rc.levels.emplace_back(plan.axes[a].name, c.levels[a]);
  operating_point(spec.parameters, rc);
  rc.parameters = parameters_of(spec.parameters);
  return rc;
}

}  // namespace dicamp::campaign::run_detail
