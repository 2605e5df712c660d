// Reading a campaign file's [campaign] header, its [template] with the aircraft and ship files
// it names, and its phases (the axes: plan_axes.cpp).
#include <filesystem>

#include "campaign/config/param_toml.hpp"
#include "campaign/io/atomic_file.hpp"
#include "campaign/plan/campaign_params.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign::plan_detail {

std::vector<Override> Planner::read_overrides(const toml::table* t, const std::string& display,
                                              int line) {
  std::vector<Override> out;
  if (!t) return out;
  for (const char* what : {"set", "scale"}) {
    const toml::node* n = t->get(what);
    if (!n) continue;
    const toml::table* tab = n->as_table();
    if (!tab)
      fail_at(path_, {line_of(*n, line), display + "." + what}, "must be a table of dotted keys");
    std::vector<std::tuple<std::string, std::string, const toml::node*>> flat;
    flatten(*tab, "", display + "." + what, flat);
    for (auto& [key, shown, node] : flat)
      out.push_back(make_override(path_, key, shown, line_of(*node, line), node,
                                  std::string_view(what) == "scale"));
  }
  return out;
}

void Planner::read_header(const TomlTableReader& root) {
  const TomlTableReader c = root.required_table("campaign");
  CampaignHeader h;
  read_described(c, h);  // cases are "<name>/<id>": a name, no '/', at most 64 characters
  plan_.name = h.name;
  plan_.seed = h.seed;
  plan_.cycles_per_year = h.cycles_per_year;
  plan_.design_life_cycles = h.design_life_cycles;
  plan_.fatigue_channels = h.fatigue_channels;
  plan_.fatigue_gate = h.fatigue_gate;
  plan_.timeseries_channels = h.timeseries_channels;
  plan_.peak_window_s = h.peak_window_s;
  plan_.peak_channels = h.peak_channels;
  if (plan_.peak_window_s > 0 && plan_.peak_channels.empty())
    c.fail("peak_channels",
           "missing: peak_window_s needs the channels whose peaks the windows frame");
  if (plan_.peak_window_s > 0 && plan_.timeseries_channels.empty())
    c.fail("peak_window_s", "needs timeseries_channels (the channels stored in the windows)");
  read_limits(c);
  read_derived(c);
  read_record_length(c);
  c.finish();
}

void Planner::read_record_length(const TomlTableReader& c) {
  const std::optional<TomlTableReader> t = c.optional_table("record_length");
  if (!t) return;
  read_described(*t, plan_.record_length);
  if (const std::string e = record_length_problem(plan_.record_length); !e.empty())
    t->fail("min_s", e.substr(e.find(": ") + 2));
  plan_.record_length_where =
      t->file() + ":" + std::to_string(t->line_of("channels")) + ": " + t->dotted("channels");
}

void Planner::read_limits(const TomlTableReader& c) {
  for (const TomlTableReader& l : c.table_array("limit")) {
    LimitKeys k;
    read_described(l, k);
    if (!k.min && !k.max) l.fail("max", "missing required key (a limit needs min or max)");
    Limit lim;
    lim.channels = k.channels;
    lim.min = k.min.value_or(lim.min);
    lim.max = k.max.value_or(lim.max);
    if (lim.min > lim.max) l.fail("min", "must not exceed max");
    plan_.limits.push_back(lim);
  }
}

void Planner::read_derived(const TomlTableReader& c) {
  for (const TomlTableReader& d : c.table_array("derived")) {
    DerivedKeys k;
    read_described(d, k);
    DerivedChannel dc;
    dc.name = k.name;
    if (dc.name.empty() || dc.name.find_first_of("/ ,*?") != std::string::npos)
      d.fail("name", "must be a non-empty channel name without '/', ' ', ',', '*' or '?'");
    for (const auto& other : plan_.derived)
      if (other.name == dc.name) d.fail("name", "duplicate derived channel name");
    dc.unit = k.unit;
    dc.offset = k.offset;
    dc.gate = k.gate;
    dc.terms = std::move(k.terms);
    if (dc.terms.empty()) d.fail("terms", "needs at least one \"channel\" = factor");
    dc.where = d.file() + ":" + std::to_string(d.line_of("terms")) + ": " + d.dotted("terms");
    plan_.derived.push_back(std::move(dc));
  }
}

void Planner::read_template(const TomlTableReader& root) {
  if (!root.has("template"))
    root.fail("template",
              "missing required key (the case template: [template.case], [template.motion], ...)");
  const toml::node* t = raw_->get("template");
  template_ = t->as_table();
  template_line_ = line_of(*t, 1);
  if (!template_)
    fail_at(path_, {template_line_, "template"}, "must be a table (a case file's tables)");
  const toml::table* cs = (*template_)["case"].as_table();
  if (!cs) fail_at(path_, {template_line_, "template.case"}, "missing required table");
  if (cs->get("seed"))
    fail_at(path_, template_origin("case.seed"),
            "not allowed: case seeds are derived from [campaign] seed and the case id");
  load_base_file("aircraft", base_aircraft_, aircraft_file_, base_aircraft_hash_);
  load_base_file("ship", base_ship_, ship_file_, base_ship_hash_);
}

// The base aircraft or ship file that [template.case] `key` names (relative to the campaign
// file), parsed, with the checksum of its canonical text.
void Planner::load_base_file(const char* key, toml::table& out, std::string& file,
                             std::string& hash) {
  const toml::table* cs = (*template_)["case"].as_table();
  const fs::path dir = fs::path(path_).parent_path();
  const toml::node* n = cs->get(key);
  const Origin o = template_origin(std::string("case.") + key);
  if (!n || !n->is_string()) fail_at(path_, o, "missing required key (a file name)");
  const std::string rel = n->value<std::string>().value_or("");
  file = fs::path(rel).is_absolute() ? rel : (dir / rel).lexically_normal().string();
  std::string text;
  try {
    text = read_input_file(file);
  } catch (const InputError& e) {
    throw InputError(path_ + ":" + std::to_string(o.line) + ": " + o.display + " = " +
                     quoted_text(rel) + ": " + e.what());
  }
  try {
    out = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  hash = bytes_checksum(serialize(out));
}

Origin Planner::template_origin(const std::string& key) const {
  const toml::node* n = template_;
  std::size_t start = 0;
  while (n && start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    const std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const toml::table* t = n->as_table();
    const toml::node* next = t ? t->get(part) : nullptr;
    if (!next) break;
    n = next;
    if (dot == std::string::npos) return {line_of(*n, template_line_), "template." + key};
    start = dot + 1;
  }
  return {n ? line_of(*n, template_line_) : template_line_, "template." + key};
}

void Planner::read_phases(const TomlTableReader& root) {
  const auto arr = root.table_array("phase");
  const toml::array* raw = (*raw_)["phase"].as_array();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const TomlTableReader& t = arr[i];
    PhaseKeys k;
    read_described(t, k);
    Phase ph;
    ph.name = k.name;
    for (const auto& other : phases_)
      if (other.name == ph.name) t.fail("name", "duplicate phase name");
    ph.time_s = k.time_s;
    ph.overrides = read_overrides(raw->get(i)->as_table(), t.prefix(), t.line());
    phases_.push_back(std::move(ph));
  }
  if (phases_.empty()) phases_.push_back(Phase{"all", 1.0, {}});
}

}  // namespace dicamp::campaign::plan_detail
