// Reading every planned combination through the case reader, with its messages mapped
// back to the campaign file's line and key (a level, a phase or the template).
#include <algorithm>
#include <cctype>

#include "campaign/config/case_config.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"

namespace dicamp::campaign::plan_detail {

// A template value that every phase or level replaces reaches no case, so no combination
// reads it; it is still a number in the file, and a wrong one (NaN, 1e308) is bad input.
// The first case is read again with the template's own values where it has them (the
// overrides only where it has none): an error names the template's line.
void Planner::validate_template_values(const std::vector<const Override*>& applied,
                                       const std::string& air_text, const std::string& ship_text) {
  toml::table cas = *template_;
  bool shadowed = false;
  std::map<std::string, Origin> origins;
  for (const Override* o : applied) {
    if (template_sets(template_, *o)) {
      shadowed = true;
      continue;
    }
    if (o->file == 0) {
      apply_override(path_, cas, *o);
      origins[o->target] = o->origin;
    } else {
      origins[o->target] = o->origin;
    }
  }
  if (!shadowed) return;  // the first case read the template's values already
  toml::table& c = *cas["case"].as_table();
  c.insert_or_assign("name", plan_.name + "/template");
  c.insert_or_assign("seed", static_cast<std::int64_t>(1));
  if (!air_text.empty()) c.insert_or_assign("aircraft", std::string(kAircraftPlaceholder));
  if (!ship_text.empty()) c.insert_or_assign("ship", std::string(kShipPlaceholder));
  read_combination(serialize(cas), air_text, ship_text, origins);
}

// Rewrites "<vpath>:<line>: <key> = v: rule" from the case reader into the campaign file's
// terms: the line and key where the value was set (a level, a phase or the template).
std::string Planner::map_error(const std::string& msg, const std::string& vpath,
                               const std::string& prefix,
                               const std::map<std::string, Origin>& origins) const {
  if (!msg.starts_with(vpath + ":")) return msg;
  std::size_t pos = vpath.size() + 1;
  while (pos < msg.size() && std::isdigit(static_cast<unsigned char>(msg[pos]))) ++pos;
  if (msg.compare(pos, 2, ": ") != 0) return msg;
  pos += 2;
  std::size_t end = msg.find(" = ", pos);
  const std::size_t colon = msg.find(": ", pos);
  if (end == std::string::npos || (colon != std::string::npos && colon < end)) end = colon;
  if (end == std::string::npos) end = msg.size();
  std::string key = msg.substr(pos, end - pos);
  std::string rest = msg.substr(end);
  // One element of an array the override set ("attach_m[0] = 150"): the override's line, with
  // the element named after the level ("axis[0].values[0][0] = 150").
  if (!origins.count(prefix + key) && key.ends_with(']')) {
    const std::size_t open = key.rfind('[');
    const bool index = open != std::string::npos && open + 2 < key.size() &&
                       std::all_of(key.begin() + static_cast<long>(open) + 1, key.end() - 1,
                                   [](unsigned char ch) { return std::isdigit(ch); });
    if (index && origins.count(prefix + key.substr(0, open))) {
      rest = key.substr(open) + rest;
      key.resize(open);
    }
  }
  Origin o;
  if (auto it = origins.find(prefix + key); it != origins.end())
    o = it->second;
  else if (prefix.empty())
    o = template_origin(key);
  else
    return msg;  // an aircraft/ship file value not overridden: the file's own line is right
  return path_ + ":" + std::to_string(o.line) + ": " + o.display + rest;
}

void Planner::read_combination(const std::string& case_text, const std::string& air_text,
                               const std::string& ship_text,
                               const std::map<std::string, Origin>& origins, ParameterLog* log) {
  ResolvedFiles resolved;
  resolved.cache = &file_cache_;
  if (!air_text.empty())
    resolved.aircraft = &air_text, resolved.aircraft_path = plan_.aircraft_virtual_path;
  if (!ship_text.empty()) resolved.ship = &ship_text, resolved.ship_path = plan_.ship_virtual_path;
  try {
    const TomlDocument doc =
        TomlDocument::parse_string(case_text, plan_.case_virtual_path, LogTarget{log, {}});
    const TomlTableReader root = doc.root();
    const CaseSpec spec = read_case(root, resolved);
    root.finish();
    if ((!plan_.derived.empty() || plan_.record_length.converged()) && !derived_checked_)
      check_derived_channels(spec);
  } catch (const InputError& e) {
    std::string m = map_error(e.what(), plan_.case_virtual_path, "", origins);
    if (resolved.aircraft)
      m = map_error(m, resolved.aircraft_path, std::string(kAircraftPrefix), origins);
    if (resolved.ship) m = map_error(m, resolved.ship_path, std::string(kShipPrefix), origins);
    throw InputError(m);
  }
}

namespace {
std::string join_names(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& n : v) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

// The channel registry exists only once the model is built: the derived channels' terms (and
// a converged record length's monitored channels) are checked once, against the first case read.
void Planner::check_derived_channels(const CaseSpec& spec) {
  const PreparedCase pc = prepare_case(spec);
  const auto& reg = pc.simulation->channels();
  for (const auto& d : plan_.derived) {
    if (reg.find(d.name) >= 0)
      throw InputError(d.where + ": derived channel '" + d.name +
                       "' has the name of a model channel");
    for (const auto& [ch, f] : d.terms)
      if (reg.find(ch) < 0)
        throw InputError(d.where + ".\"" + ch +
                         "\": unknown channel (`dicamp simulate CASE --list-channels` lists them)");
  }
  if (plan_.record_length.converged()) {
    std::vector<std::string> stored;
    if (!plan_.fatigue_channels.empty())
      for (const int i : reg.select(plan_.fatigue_channels)) stored.push_back(reg[i].name);
    for (const auto& d : plan_.derived) stored.push_back(d.name);
    if (monitored_channels(plan_.record_length, stored).empty())
      throw InputError(
          plan_.record_length_where + " = " + quoted_text(plan_.record_length.channels) +
          ": selects none of the stored fatigue and derived channels (" +
          (stored.empty() ? std::string("none stored: set fatigue_channels") : join_names(stored)) +
          ")");
  }
  derived_checked_ = true;
}

}  // namespace dicamp::campaign::plan_detail
