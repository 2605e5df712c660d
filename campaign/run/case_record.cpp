#include "campaign/run/case_record.hpp"

#include <optional>

#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::run_detail {
namespace {

using result_schema::CaseParameter;
using result_schema::ResultCase;

std::string format_hs(double hs) { return "Hs " + core::fixed_text(hs, 2) + " m"; }

// 17 significant digits, not the shortest text: the case records written so far hold these.
std::string format_number(double v) { return core::significant_text(v, 17); }

// The sea state a case is grouped by in post's polars and envelopes, its heading and ship speed.
void operating_point(const TomlTableReader& root, ResultCase& rc) {
  rc.sea_state.clear();
  if (const auto m = root.optional_table("motion")) {
    if (m->has("sea_state"))
      rc.sea_state = m->required_string("sea_state");
    else if (m->has("hs_m"))
      rc.sea_state = format_hs(m->required_double("hs_m"));
    rc.heading_deg = m->optional_double("heading_deg", 0.0);
    rc.speed_kn = m->optional_double("speed_kn", 0.0);
  }
  if (rc.sea_state.empty()) rc.sea_state.assign(1, '-');
}

// The reader has no type query: a key's type is the first read that accepts it (the resolved
// case was read in full before it ran, so every key holds a valid value of some type).
template <class Read>
bool attempt(Read&& read) {
  try {
    read();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

template <class T, class Format>
std::string array_text(const std::vector<T>& v, Format&& format) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format(v[i]);
  return s + "]";
}

// The value of `key` as a parameter; false for a value of no known type (a mixed array).
bool read_value(const TomlTableReader& t, const std::string& key, CaseParameter& p) {
  if (attempt([&] { p.integer_value = t.required_int64(key); }))
    p.kind = CaseParameter::integer;
  else if (attempt([&] { p.number_value = t.required_double(key); }))
    p.kind = CaseParameter::number;
  else if (attempt([&] { p.integer_value = t.required_bool(key) ? 1 : 0; }))
    p.kind = CaseParameter::integer;
  else if (attempt([&] { p.text_value = t.required_string(key); }))
    p.kind = CaseParameter::text;
  else if (attempt([&] { p.text_value = array_text(t.double_array(key), format_number); }))
    p.kind = CaseParameter::text;
  else if (attempt([&] {
             p.text_value = array_text(t.string_array(key),
                                       [](const std::string& s) { return "\"" + s + "\""; });
           }))
    p.kind = CaseParameter::text;
  else
    return false;
  return true;
}

// Every key of `t` and its sub-tables, by dotted key, in file order.
void flatten(const TomlTableReader& t, const std::string& prefix, std::vector<CaseParameter>& out) {
  for (const std::string& key : t.keys()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    std::optional<TomlTableReader> sub;
    if (attempt([&] { sub = t.optional_table(key); }) && sub) {
      flatten(*sub, name, out);
      continue;
    }
    std::vector<TomlTableReader> rows;
    if (attempt([&] { rows = t.table_array(key); }) && !rows.empty()) {
      for (std::size_t i = 0; i < rows.size(); ++i)
        flatten(rows[i], name + "[" + std::to_string(i) + "]", out);
      continue;
    }
    CaseParameter p;
    p.key = name;
    if (read_value(t, key, p)) out.push_back(std::move(p));
  }
}

}  // namespace

ResultCase case_record(const CampaignPlan& plan, const PlannedCase& c) {
  ResultCase rc;
  rc.id = c.id;
  rc.wave_seed = c.wave_seed;
  rc.weight = c.weight;
  rc.exposure_s_per_cycle = c.exposure_s_per_cycle;
  rc.phases = c.phases;
  for (std::size_t a = 0; a < c.levels.size(); ++a)
    rc.levels.emplace_back(plan.axes[a].name, c.levels[a]);
  const TomlDocument doc = TomlDocument::parse_string(c.case_text, plan.case_virtual_path);
  const TomlTableReader root = doc.root();
  operating_point(root, rc);
  flatten(root, "", rc.parameters);
  return rc;
}

}  // namespace dicamp::campaign::run_detail
