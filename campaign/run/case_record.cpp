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

template <class T, class Format>
std::string array_text(const std::vector<T>& v, Format&& format) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format(v[i]);
  return s + "]";
}

// The value of `key` as a parameter; false for a value no reader accepts (a mixed array).
bool read_value(const TomlTableReader& t, const std::string& key, CaseParameter& p) {
  switch (t.kind(key)) {
    case TomlKind::integer:
      p.kind = CaseParameter::integer;
      p.integer_value = t.required_int64(key);
      return true;
    case TomlKind::number:
      p.kind = CaseParameter::number;
      p.number_value = t.required_double(key);
      return true;
    case TomlKind::boolean:
      p.kind = CaseParameter::integer;
      p.integer_value = t.required_bool(key) ? 1 : 0;
      return true;
    case TomlKind::string:
      p.kind = CaseParameter::text;
      p.text_value = t.required_string(key);
      return true;
    case TomlKind::number_array:
      p.kind = CaseParameter::text;
      p.text_value = array_text(t.double_array(key), format_number);
      return true;
    case TomlKind::string_array:
      p.kind = CaseParameter::text;
      p.text_value =
          array_text(t.string_array(key), [](const std::string& s) { return "\"" + s + "\""; });
      return true;
    default:
      return false;
  }
}

// Every key of `t` and its sub-tables, by dotted key, in file order.
void flatten(const TomlTableReader& t, const std::string& prefix, std::vector<CaseParameter>& out) {
  for (const std::string& key : t.keys()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    const TomlKind kind = t.kind(key);
    if (kind == TomlKind::table) {
      flatten(t.required_table(key), name, out);
    } else if (kind == TomlKind::table_array) {
      const std::vector<TomlTableReader> rows = t.table_array(key);
      for (std::size_t i = 0; i < rows.size(); ++i)
        flatten(rows[i], name + "[" + std::to_string(i) + "]", out);
    } else {
      CaseParameter p;
      p.key = name;
      if (read_value(t, key, p)) out.push_back(std::move(p));
    }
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
