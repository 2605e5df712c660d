// Reading a campaign file's [[axis]] tables: levels given as `values` (with `p` or `fold`) or as
// [[axis.levels]] tables, their probabilities, and `when` conditions on the phase and on
// earlier axes.
#include <algorithm>
#include <cmath>

#include "campaign/config/param_toml.hpp"
#include "campaign/plan/campaign_params.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::plan_detail {

void Planner::read_axes(const TomlTableReader& root) {
  const auto arr = root.table_array("axis");
  const toml::array* raw = (*raw_)["axis"].as_array();
  for (std::size_t i = 0; i < arr.size(); ++i)
    axes_.push_back(read_axis(arr[i], *raw->get(i)->as_table()));
}

Axis Planner::read_axis(const TomlTableReader& t, const toml::table& rt) {
  AxisKeys k;
  read_described(t, k);
  Axis ax;
  ax.line = t.line();
  ax.name = k.name;
  if (ax.name == "phase")
    t.fail("name", "\"phase\" is reserved (conditions on the phase use when.phase)");
  for (const auto& other : axes_)
    if (other.name == ax.name) t.fail("name", "duplicate axis name");
  const auto level_tables = t.table_array("levels");
  const bool has_values = k.has_values;
  const bool fold = k.fold != AxisFold::none;
  if (has_values == !level_tables.empty())
    t.fail(has_values ? "levels" : "values",
           "give either values (with p or fold) or [[axis.levels]]");
  if (has_values)
    read_value_levels(t, rt, k, ax);
  else
    read_table_levels(t, rt, k.key, level_tables, ax);
  double sum = 0.0;
  for (const auto& lv : ax.levels) sum += lv.p;
  if (std::abs(sum - 1.0) > 1e-9) {
    const std::string last = has_values ? t.dotted("p") : level_tables.back().dotted("p");
    const int line = has_values ? (fold ? t.line_of("values") : t.line_of("p"))
                                : level_tables.back().line_of("p");
    throw InputError(path_ + ":" + std::to_string(line) + ": " + last + ": probabilities of axis " +
                     ax.name + " sum to " + core::number_text(sum) +
                     ", must sum to 1 (within 1e-9)");
  }
  // when = { phase = ["recovery_1", ...], sea_state = "5" }: conditions on the phase and on
  // earlier axes (their level names); the axis applies only when all hold.
  if (k.has_when) read_when(t, rt, ax);
  return ax;
}

// `values = [...]` with `p = [...]` or `fold`: one level per value, each setting the axis key.
void Planner::read_value_levels(const TomlTableReader& t, const toml::table& rt,
                                const AxisKeys& keys, Axis& ax) {
  const std::string& key = keys.key;
  if (key.empty()) t.fail("key", "missing required key (values set this key)");
  const toml::array* vals = rt["values"].as_array();
  if (!vals || vals->empty()) t.fail("values", "must be a non-empty array");
  std::vector<double> p = keys.p;
  if (keys.fold != AxisFold::none) {
    if (t.has("p")) t.fail("p", "not allowed with fold (fold computes the probabilities)");
    p = fold_probabilities(t, *vals);
  } else if (!t.has("p")) {
    t.fail("p", "missing required key (one probability per value, or fold)");
  } else if (p.size() != vals->size()) {
    t.fail("p", "expected " + std::to_string(vals->size()) + " numbers (one per value), got " +
                    std::to_string(p.size()));
  }
  for (std::size_t k = 0; k < vals->size(); ++k) {
    const toml::node& v = *vals->get(k);
    Level lv;
    lv.name = v.is_string() ? v.value<std::string>().value_or("")
                            : core::number_text(v.value<double>().value_or(0.0));
    lv.p = p[k];
    lv.overrides.push_back(make_override(path_, key,
                                         t.dotted("values") + "[" + std::to_string(k) + "]",
                                         line_of(v, t.line()), &v, false));
    ax.levels.push_back(std::move(lv));
  }
}

// Equal time at all headings 0..360 in steps of `step`: 0 and 180 stand for themselves,
// every heading in between also for its mirror image 360 - h.
std::vector<double> Planner::fold_probabilities(const TomlTableReader& t, const toml::array& vals) {
  std::vector<double> p;
  const double step = vals.size() > 1 ? vals.get(1)->value<double>().value_or(0.0) : 0.0;
  const double n360 = step > 0 ? 360.0 / step : 0.0;
  for (std::size_t k = 0; k < vals.size(); ++k) {
    const double v = vals.get(k)->value<double>().value_or(-1.0);
    if (!(step > 0) || std::abs(v - static_cast<double>(k) * step) > 1e-9 ||
        std::abs(n360 - std::round(n360)) > 1e-9 ||
        std::abs(vals.get(vals.size() - 1)->value<double>().value_or(0.0) - 180.0) > 1e-9)
      fail_at(
          path_,
          {line_of(*vals.get(k), t.line()), t.dotted("values") + "[" + std::to_string(k) + "]"},
          "fold = \"port_starboard\" needs values 0, step, 2 step, ..., 180 with 360/step whole");
    p.push_back((k == 0 || k + 1 == vals.size() ? 1.0 : 2.0) / std::round(n360));
  }
  return p;
}

// [[axis.levels]]: each level a table with its name, p, and `value` (the axis key) or set/scale.
void Planner::read_table_levels(const TomlTableReader& t, const toml::table& rt,
                                const std::string& key,
                                const std::vector<TomlTableReader>& level_tables, Axis& ax) {
  if (t.has("p")) t.fail("p", "belongs to each level (levels[i].p) when levels are tables");
  const toml::array* rl = rt["levels"].as_array();
  for (std::size_t k = 0; k < level_tables.size(); ++k) {
    const TomlTableReader& l = level_tables[k];
    LevelKeys keys;
    read_described(l, keys);
    Level lv;
    lv.name = keys.name;
    for (const auto& other : ax.levels)
      if (other.name == lv.name) l.fail("name", "duplicate level name");
    lv.p = keys.p;
    const toml::table* lt = rl->get(k)->as_table();
    if (keys.has_value) {
      if (key.empty()) l.fail("value", "needs the axis key (axis." + ax.name + ".key)");
      lv.overrides.push_back(make_override(path_, key, l.dotted("value"), l.line_of("value"),
                                           lt->get("value"), false));
    }
    for (auto& o : read_overrides(lt, l.prefix(), l.line())) lv.overrides.push_back(std::move(o));
    ax.levels.push_back(std::move(lv));
  }
}

void Planner::read_when(const TomlTableReader& t, const toml::table& rt, Axis& ax) {
  const toml::node* wn = rt.get("when");
  const toml::table* w = wn->as_table();
  if (!w) t.fail("when", "must be a table {axis = level or [levels]}");
  for (const auto& [k, node] : *w) {
    const std::string ref(k.str());
    const Origin o{line_of(node, t.line()), t.dotted("when") + "." + ref};
    std::vector<std::string> names;
    Condition cond = read_condition(ref, node, o, names);
    if (!ax.when_text.empty()) ax.when_text += " and ";
    ax.when_text += ref + " in {";
    for (std::size_t q = 0; q < cond.levels.size(); ++q)
      ax.when_text += (q ? "," : "") + names[static_cast<std::size_t>(cond.levels[q])];
    ax.when_text += "}";
    ax.when.push_back(std::move(cond));
  }
}

// One `ref = level or [levels]` of a `when` table; `names` gets the level names of `ref`.
Condition Planner::read_condition(const std::string& ref, const toml::node& node, const Origin& o,
                                  std::vector<std::string>& names) const {
  Condition cond;
  if (ref == "phase") {
    cond.axis = -1;
    for (const auto& ph : phases_) names.push_back(ph.name);
  } else {
    auto it =
        std::find_if(axes_.begin(), axes_.end(), [&](const Axis& a) { return a.name == ref; });
    if (it == axes_.end()) {
      std::string valid = "phase";
      for (const auto& a : axes_) valid += ", " + a.name;
      fail_at(path_, o,
              "unknown axis (a condition refers to the phase or an earlier axis: " + valid + ")");
    }
    cond.axis = static_cast<int>(it - axes_.begin());
    for (const auto& lv : it->levels) names.push_back(lv.name);
  }
  std::vector<const toml::node*> wanted;
  if (const auto* a = node.as_array())
    for (const auto& e : *a) wanted.push_back(&e);
  else
    wanted.push_back(&node);
  if (wanted.empty()) fail_at(path_, o, "empty condition (the axis could never apply)");
  for (const toml::node* e : wanted) {
    const std::string want = e->is_string() ? e->value<std::string>().value_or("")
                                            : core::number_text(e->value<double>().value_or(NAN));
    auto li = std::find(names.begin(), names.end(), want);
    if (li == names.end()) {
      std::string valid;
      for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
      fail_at(path_, o, "\"" + want + "\": no such level (valid values are " + valid + ")");
    }
    cond.levels.push_back(static_cast<int>(li - names.begin()));
  }
  return cond;
}

}  // namespace dicamp::campaign::plan_detail
