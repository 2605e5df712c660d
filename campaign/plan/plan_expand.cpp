// Expanding a campaign's phases and axes into its combinations, and each combination into a
// resolved case: same parameters, same id, one case whose weight sums theirs.
#include <algorithm>
#include <filesystem>

#include "campaign/io/atomic_file.hpp"
#include "campaign/plan/planner.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign::plan_detail {

bool holds(const Condition& c, const std::vector<int>& chosen, std::size_t phase) {
  const int v = c.axis < 0 ? static_cast<int>(phase) : chosen[static_cast<std::size_t>(c.axis)];
  return std::find(c.levels.begin(), c.levels.end(), v) != c.levels.end();
}

// Counts the combinations that expand() would resolve; false as soon as there are more than
// kMaxCombinations (the count itself is cheap: no case is resolved).
bool Planner::count(std::size_t axis, std::vector<int>& chosen, std::size_t phase,
                    std::size_t& n) const {
  if (axis == axes_.size()) return ++n <= kMaxCombinations;
  const Axis& ax = axes_[axis];
  const bool active = std::all_of(ax.when.begin(), ax.when.end(),
                                  [&](const Condition& c) { return holds(c, chosen, phase); });
  bool ok = true;
  if (!active) {
    chosen[axis] = -1;
    ok = count(axis + 1, chosen, phase, n);
  } else {
    for (std::size_t l = 0; ok && l < ax.levels.size(); ++l) {
      if (ax.levels[l].p == 0.0) continue;
      chosen[axis] = static_cast<int>(l);
      ok = count(axis + 1, chosen, phase, n);
    }
  }
  chosen[axis] = -1;
  return ok;
}

void Planner::expand(std::size_t axis, std::vector<int>& chosen, double p, std::size_t phase) {
  if (axis == axes_.size()) {
    resolve(chosen, p, phase);
    return;
  }
  const Axis& ax = axes_[axis];
  const bool active = std::all_of(ax.when.begin(), ax.when.end(),
                                  [&](const Condition& c) { return holds(c, chosen, phase); });
  if (!active) {
    chosen[axis] = -1;
    expand(axis + 1, chosen, p, phase);
    return;
  }
  for (std::size_t l = 0; l < ax.levels.size(); ++l) {
    if (ax.levels[l].p == 0.0) continue;  // never occurs: no case
    chosen[axis] = static_cast<int>(l);
    if (!covering_pass_) plan_.axes[axis].active++;
    expand(axis + 1, chosen, p * ax.levels[l].p, phase);
  }
  chosen[axis] = -1;
}

CaseOverlays overlays_of(const std::string& file, const std::vector<Phase>& phases,
                         const std::vector<Axis>& axes, const std::vector<int>& chosen,
                         std::size_t phase) {
  CaseOverlays k;
  k.cas = std::make_shared<TomlOverlay>();
  // One key set twice, or a key and a value inside it (an array and one of its elements, a
  // table of an array and one of its keys): which one holds would depend on the order of the
  // phases and axes.
  const auto overlapping = [](const std::string& a, const std::string& b) {
    const std::string& shorter = a.size() <= b.size() ? a : b;
    const std::string& longer = a.size() <= b.size() ? b : a;
    return longer.compare(0, shorter.size(), shorter) == 0 &&
           (longer.size() == shorter.size() || longer[shorter.size()] == '.' ||
            longer[shorter.size()] == '[');
  };
  auto add_all = [&](const std::vector<Override>& list) {
    for (const Override& o : list) {
      k.applied.push_back(&o);
      for (const auto& [key, origin] : k.origins)
        if (overlapping(key, o.key_text))
          fail_at(file, o.origin,
                  "contradicts " + origin.display + " (line " + std::to_string(origin.line) +
                      "): both set " +
                      (key == o.key_text                ? o.target
                       : key.size() < o.key_text.size() ? key
                                                        : o.key_text) +
                      " in one case; make their conditions exclusive");
      k.origins[o.key_text] = o.origin;
      std::shared_ptr<TomlOverlay>& target = o.file == 0 ? k.cas : o.file == 1 ? k.air : k.ship;
      if (!target) target = std::make_shared<TomlOverlay>();
      add_to_overlay(*target, file, o);
    }
  };
  add_all(phases[phase].overrides);
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (chosen[a] >= 0) add_all(axes[a].levels[static_cast<std::size_t>(chosen[a])].overrides);
  return k;
}

// Every override against the file it changes, once (the files are the same for every
// combination): what apply_override would refuse is refused before any case is read.
void Planner::check_overrides() const {
  auto check_all = [&](const std::vector<Override>& list) {
    for (const Override& o : list)
      check_override(path_,
                     o.file == 0   ? *template_
                     : o.file == 1 ? base_aircraft_
                                   : base_ship_,
                     o);
  };
  for (const Phase& ph : phases_) check_all(ph.overrides);
  for (const Axis& ax : axes_)
    for (const Level& l : ax.levels) check_all(l.overrides);
}

// (Its overrides were checked against each other by overlays_of, for the case's read.)
Combination Planner::combine(const std::vector<int>& chosen, std::size_t phase) const {
  Combination k{*template_, {}, {}};
  auto apply_all = [&](const std::vector<Override>& list) {
    for (const Override& o : list) {
      if (o.file == 1 && !k.air) k.air = base_aircraft_;
      if (o.file == 2 && !k.ship) k.ship = base_ship_;
      apply_override(path_, o.file == 0 ? k.cas : o.file == 1 ? *k.air : *k.ship, o);
    }
  };
  apply_all(phases_[phase].overrides);
  for (std::size_t a = 0; a < axes_.size(); ++a)
    if (chosen[a] >= 0) apply_all(axes_[a].levels[static_cast<std::size_t>(chosen[a])].overrides);
  return k;
}

// Adds a combination to the case of the same id if there is one already.
bool Planner::merge_into_known(const std::string& id_hex, double weight,
                               const std::string& phase_name) {
  auto it = by_id_.find(id_hex);
  if (it == by_id_.end()) return false;
  PlannedCase& pc = plan_.cases[it->second];
  pc.weight += weight;
  pc.exposure_s_per_cycle += weight;
  pc.combinations++;
  if (("+" + pc.phases + "+").find("+" + phase_name + "+") == std::string::npos)
    pc.phases += "+" + phase_name;
  return true;
}

// A record whose levels changed the aircraft or ship file names the resolved text it carries
// (/case/aircraft_toml, /case/ship_toml) instead of the template's file.
void name_resolved_files(Combination& k) {
  toml::table& c = *k.cas["case"].as_table();
  if (k.air) c.insert_or_assign("aircraft", std::string(kAircraftPlaceholder));
  if (k.ship) c.insert_or_assign("ship", std::string(kShipPlaceholder));
}

// The first pass reads a covering set only (the first combination of every phase and of every
// level), so that a bad value in a level is named at once, not after the thousands of
// combinations the full pass reads before it reaches that level.
bool Planner::first_of_a_level(const std::vector<int>& chosen, std::size_t phase) {
  bool fresh = !phase_read_[phase];
  phase_read_[phase] = true;
  for (std::size_t a = 0; a < axes_.size(); ++a) {
    if (chosen[a] < 0) continue;
    auto&& read = level_read_[a][static_cast<std::size_t>(chosen[a])];
    if (!read) fresh = true;
    read = true;
  }
  return fresh;
}

void Planner::resolve(const std::vector<int>& chosen, double p, std::size_t phase) {
  if (covering_pass_) {
    if (!first_of_a_level(chosen, phase)) return;
    read_combination(overlays_of(path_, phases_, axes_, chosen, phase));
    return;
  }
  const CaseOverlays k = overlays_of(path_, phases_, axes_, chosen, phase);
  // Every combination is read (its errors named at the campaign's lines): the id is its
  // parameters as read, not its text.
  ParameterLog log;
  read_combination(k, &log);
  // The aircraft and ship files' values are in it under their override prefixes, read files by
  // content; the case's name and wave seed derive from the id, its files' names are not
  // parameters (case_identity leaves them out).
  // A converged record length gives the case another id but the wave seed of its fixed twin
  // (the seed of the parameters alone): its record is a prefix of the fixed record.
  const std::string record_length = record_length_identity(plan_.record_length);
  const std::uint64_t physics_id = record_length.empty() ? case_identity(std::move(log), plan_.seed)
                                                         : case_identity(log, plan_.seed);
  const std::uint64_t id =
      record_length.empty() ? physics_id : case_identity(std::move(log), plan_.seed, record_length);
  const std::string id_hex = hex16(id);
  const std::uint64_t wave_seed = derive_wave_seed(plan_.seed, physics_id);
  const Phase& ph = phases_[phase];
  const double weight = p * ph.time_s;  // normalised by the total phase time at the end
  plan_.phases[phase].p_sum += p;
  plan_.phases[phase].combinations++;
  plan_.combinations++;
  if (merge_into_known(id_hex, weight, ph.name)) return;

  PlannedCase pc;
  pc.id = id_hex;
  pc.wave_seed = wave_seed;
  pc.weight = weight;
  pc.exposure_s_per_cycle = weight;
  pc.combinations = 1;
  pc.phases = ph.name;
  pc.chosen = chosen;
  pc.phase = phase;
  for (std::size_t a = 0; a < axes_.size(); ++a)
    pc.levels.push_back(chosen[a] < 0 ? "-"
                                      : axes_[a].levels[static_cast<std::size_t>(chosen[a])].name);
  record_texts(chosen, phase, pc);
  if (options_.validate && !template_checked_) {
    validate_template_values(k);
    template_checked_ = true;
  }
  by_id_.emplace(id_hex, plan_.cases.size());
  plan_.cases.push_back(std::move(pc));
}

// The texts a case's results carry (/case/toml and the resolved aircraft and ship files, README
// "HDF5 layout"): the template and files with the case's overrides written in, its name and
// wave seed in [case]. For the record only: the solver's case is read over the parsed files
// (read_planned_case).
void Planner::record_texts(const std::vector<int>& chosen, std::size_t phase, PlannedCase& pc) {
  Combination k = combine(chosen, phase);
  const std::string air_text = k.air ? serialize(*k.air) : std::string();
  const std::string ship_text = k.ship ? serialize(*k.ship) : std::string();
  name_resolved_files(k);
  toml::table& c = *k.cas["case"].as_table();
  c.insert_or_assign("name", plan_.name + "/" + pc.id);
  c.insert_or_assign("seed", static_cast<std::int64_t>(pc.wave_seed));
  pc.duration_s = c["duration_s"].value<double>().value_or(0.0);
  pc.ramp_s = c["ramp_s"].value<double>().value_or(20.0);
  pc.case_text = serialize(k.cas);
  auto intern = [&](const std::string& text) {
    auto [it, fresh] = file_index_.emplace(text, static_cast<int>(plan_.resolved_files.size()));
    if (fresh) plan_.resolved_files.push_back(text);
    return it->second;
  };
  if (k.air) pc.aircraft_text = intern(air_text);
  if (k.ship) pc.ship_text = intern(ship_text);
}

// The plan's phases (with their time shares) and axes as read; returns the total phase time.
double Planner::summarise_phases_and_axes() {
  double total_time = 0.0;
  for (const auto& ph : phases_) {
    total_time += ph.time_s;
    plan_.phases.push_back({ph.name, ph.time_s, 0.0, 0.0, 0});
  }
  for (auto& ph : plan_.phases) ph.share = ph.time_s / total_time;
  for (const auto& ax : axes_) {
    PlannedAxis pa;
    pa.name = ax.name;
    for (const auto& l : ax.levels) {
      pa.levels.push_back(l.name);
      pa.p.push_back(l.p);
    }
    pa.when = ax.when_text;
    plan_.axes.push_back(std::move(pa));
    level_read_.emplace_back(ax.levels.size(), false);
  }
  phase_read_.assign(phases_.size(), false);
  return total_time;
}

void Planner::check_combination_count() const {
  std::vector<int> chosen(axes_.size(), -1);
  std::size_t n = 0;
  for (std::size_t ph = 0; ph < phases_.size(); ++ph)
    if (!count(0, chosen, ph, n))
      throw InputError(path_ + ":" + std::to_string(axes_.empty() ? 1 : axes_.back().line) +
                       ": axis[" + std::to_string(axes_.size() - 1) +
                       "]: the phases and axes multiply to more than " +
                       std::to_string(kMaxCombinations) + " combinations (split the campaign)");
}

CampaignPlan Planner::run() {
  plan_.path = std::filesystem::absolute(path_)
                   .lexically_normal()
                   .string();  // the store records it; post re-plans from it
  plan_.config_text = read_input_file(path_);
  plan_.config_hash = bytes_checksum(plan_.config_text);
  const fs::path p(path_);
  plan_.case_virtual_path = (p.parent_path() / (p.stem().string() + ".case.toml")).string();
  const TomlDocument doc = TomlDocument::parse_string(plan_.config_text, path_);
  raw_ = std::make_shared<toml::table>(toml::parse(plan_.config_text, path_));
  const TomlTableReader root = doc.root();
  read_header(root);
  read_template(root);
  read_phases(root);
  read_axes(root);
  root.finish();

  const double total_time = summarise_phases_and_axes();
  check_combination_count();
  check_overrides();
  std::vector<int> chosen(axes_.size(), -1);
  for (const bool covering : {true, false}) {
    covering_pass_ = covering;
    for (std::size_t ph = 0; ph < phases_.size(); ++ph) expand(0, chosen, 1.0, ph);
  }
  for (auto& c : plan_.cases) {
    c.weight /= total_time;  // (product of p) x time share
  }
  std::sort(plan_.cases.begin(), plan_.cases.end(),
            [](const PlannedCase& a, const PlannedCase& b) { return a.id < b.id; });
  auto source = std::make_shared<PlanSource>();
  source->raw = raw_;
  source->template_table = template_;
  source->path = path_;
  source->phases = std::move(phases_);
  source->axes = std::move(axes_);
  plan_.source = std::move(source);
  return std::move(plan_);
}

}  // namespace dicamp::campaign::plan_detail
