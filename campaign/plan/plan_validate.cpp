// Reading every planned combination through the case reader, with its messages mapped
// back to the campaign file's line and key (a level, a phase or the template).

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_overlay.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"

namespace dicamp::campaign::plan_detail {

// A template value that every phase or level replaces reaches no case, so no combination
// reads it; it is still a number in the file, and a wrong one (NaN, 1e308) is bad input.
// The first case is read again with the template's own values where it has them (the
// overrides only where it has none): an error names the template's line.
void Planner::validate_template_values(const CaseOverlays& first) {
  CaseOverlays k;
  k.cas = std::make_shared<TomlOverlay>();
  k.air = first.air;
  k.ship = first.ship;
  bool shadowed = false;
  for (const Override* o : first.applied) {
    if (o->file != 0) continue;
    if (template_sets(template_, *o)) {
      shadowed = true;
      continue;
    }
    add_to_overlay(*k.cas, path_, *o);
  }
  if (!shadowed) return;  // the first case read the template's values already
  read_combination(k);
}

// The reader's error at a key of the template (read as the case file, at the campaign's
// virtual case path), in the campaign file's terms: the template's line and key. The values a
// phase or level set, and those inside them, are named at their own lines by the reader itself
// (the overlay's origins).
KeyError Planner::template_error(const KeyError& e) const {
  const Origin o = template_origin(e.key());
  return KeyError(path_, o.line, o.display, e.element(), e.detail());
}

void Planner::read_combination(const CaseOverlays& k, ParameterLog* log) {
  ResolvedFiles resolved;
  resolved.cache = &file_cache_;
  resolved.aircraft = k.air;
  resolved.ship = k.ship;
  try {
    const TomlDocument doc =
        TomlDocument::view({raw_, template_}, plan_.case_virtual_path, LogTarget{log, {}}, k.cas);
    const TomlTableReader root = doc.root();
    const CaseSpec spec = read_case(root, resolved);
    root.finish();
    if ((!plan_.derived.empty() || plan_.record_length.converged()) && !derived_checked_)
      check_derived_channels(spec);
  } catch (const KeyError& e) {
    if (e.file() == plan_.case_virtual_path) throw template_error(e);
    throw;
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
