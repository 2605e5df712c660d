#include "campaign/plan/campaign_plan.hpp"

#include "campaign/config/physical_ranges.hpp"

// toml++ is configured by its CMake target for every source of dicamp_campaign (see
// toml_reader.cpp for the checks); the planner needs raw nodes to copy override values.
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <unordered_map>

#include "campaign/io/atomic_file.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

constexpr std::string_view kAircraftPrefix = "aircraft_file.";
constexpr std::string_view kShipPrefix = "ship_file.";
constexpr std::string_view kAircraftPlaceholder = "@dicamp:resolved-aircraft@";
constexpr std::string_view kShipPlaceholder = "@dicamp:resolved-ship@";
// Factor combinations of one campaign (phases x levels): 100x the reference study's 10,738. A
// few dozen two-level axes multiply to billions, which planning would not finish.
constexpr std::size_t kMaxCombinations = 1'000'000;

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string fmt_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string serialize(const toml::table& t) {
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::format_flags::none);
  return os.str();
}

std::string toml_string_literal(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

int line_of(const toml::node& n, int fallback) {
  const auto l = static_cast<int>(n.source().begin.line);
  return l > 0 ? l : fallback;
}

// Where an override comes from: the campaign file's line and the key as the user wrote it.
struct Origin {
  int line = 0;
  std::string display;  // axis[1].levels[0].set."motion.heading_deg"
};

// One path element: a key, optionally indexed into an array of tables ("station[1]").
struct PathPart {
  std::string key;
  int index = -1;
};

struct Override {
  std::string target;  // "case.duration_s", "aircraft_file.station[0].oleo.gas_volume_m3"
  std::vector<PathPart> parts;  // target without the file prefix
  int file = 0;                 // 0 case, 1 aircraft, 2 ship
  bool scale = false;
  const toml::node* value = nullptr;  // set
  double factor = 1.0;                // scale
  Origin origin;
};

[[noreturn]] void fail_at(const std::string& file, const Origin& o, std::string_view what) {
  throw InputError(file + ":" + std::to_string(o.line) + ": " + o.display + ": " + std::string(what));
}

std::vector<PathPart> parse_path(const std::string& file, const Origin& o, std::string_view dotted) {
  std::vector<PathPart> parts;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    std::string_view part = dotted.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    PathPart p;
    if (const auto br = part.find('['); br != std::string_view::npos) {
      if (part.back() != ']') fail_at(file, o, "bad key path (expected name[index])");
      const auto idx = part.substr(br + 1, part.size() - br - 2);
      int v = -1;
      const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
      if (r.ec != std::errc{} || r.ptr != idx.data() + idx.size() || v < 0)
        fail_at(file, o, "bad array index in key path");
      p.index = v;
      part = part.substr(0, br);
    }
    if (part.empty()) fail_at(file, o, "empty element in key path");
    p.key = std::string(part);
    parts.push_back(std::move(p));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

// Flattens a `set` or `scale` table into (dotted key, node): nested tables and quoted dotted
// keys both name paths.
void flatten(const toml::table& t, const std::string& prefix, const std::string& display_prefix,
             std::vector<std::tuple<std::string, std::string, const toml::node*>>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const bool bare = std::all_of(k.str().begin(), k.str().end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    const std::string shown = display_prefix + "." + (bare ? std::string(k.str()) : toml_string_literal(k.str()));
    if (const auto* sub = node.as_table())
      flatten(*sub, key, shown, out);
    else
      out.emplace_back(key, shown, &node);
  }
}

struct Level {
  std::string name;
  double p = 1.0;
  std::vector<Override> overrides;
};

struct Condition {
  int axis = -1;  // -1: phase
  std::vector<int> levels;
};

struct Axis {
  std::string name;
  int line = 0;
  std::vector<Level> levels;
  std::vector<Condition> when;
  std::string when_text;
};

struct Phase {
  std::string name;
  double time_s = 0.0;
  std::vector<Override> overrides;
};

class Planner {
 public:
  Planner(const std::string& path, const PlanOptions& options) : path_(path), options_(options) {}

  CampaignPlan run();

 private:
  void read_header(const TomlTableReader& root);
  void read_template(const TomlTableReader& root);
  void read_phases(const TomlTableReader& root);
  void read_axes(const TomlTableReader& root);
  std::vector<Override> read_overrides(const toml::table* level_raw, const std::string& display,
                                       int line);
  Override make_override(std::string target, std::string display, int line, const toml::node* v,
                         bool scale);
  void expand(std::size_t axis, std::vector<int>& chosen, double p, std::size_t phase);
  bool count(std::size_t axis, std::vector<int>& chosen, std::size_t phase, std::size_t& n) const;
  void resolve(const std::vector<int>& chosen, double p, std::size_t phase);
  void apply(toml::table& root, const Override& o);
  void validate_case(const std::string& case_text, const std::string& air_text,
                     const std::string& ship_text, const std::map<std::string, Origin>& origins);
  std::string map_error(const std::string& msg, const std::string& vpath, const std::string& prefix,
                        const std::map<std::string, Origin>& origins) const;
  Origin template_origin(const std::string& key) const;
  bool template_sets(const Override& o) const;
  void validate_template_values(const std::vector<const Override*>& applied, const std::string& air_text,
                                const std::string& ship_text);

  std::string path_;
  PlanOptions options_;
  CampaignPlan plan_;
  toml::table raw_;
  const toml::table* template_ = nullptr;
  int template_line_ = 1;
  toml::table base_aircraft_, base_ship_;
  std::string aircraft_file_, ship_file_;
  std::string base_aircraft_hash_, base_ship_hash_;
  std::vector<Phase> phases_;
  std::vector<Axis> axes_;
  std::unordered_map<std::string, std::size_t> by_id_;
  std::unordered_map<std::string, int> file_index_;
  std::vector<std::vector<bool>> level_validated_;
  std::vector<bool> phase_validated_;
  bool derived_checked_ = false;
  bool template_checked_ = false;
};

Override Planner::make_override(std::string target, std::string display, int line,
                                const toml::node* v, bool scale) {
  Override o;
  o.origin = {line, std::move(display)};
  o.scale = scale;
  std::string_view rest = target;
  if (rest.starts_with(kAircraftPrefix)) {
    o.file = 1;
    rest.remove_prefix(kAircraftPrefix.size());
  } else if (rest.starts_with(kShipPrefix)) {
    o.file = 2;
    rest.remove_prefix(kShipPrefix.size());
  } else {
    static constexpr std::array<std::string_view, 5> kTables{"case", "operation", "motion", "solver", "output"};
    (void)kTables;  // further case-file tables (rotor, securing, aero) are accepted generically
    if (rest.starts_with("case.seed") || rest == "case.aircraft" || rest == "case.ship")
      fail_at(path_, o.origin, "cannot be set by a level (the campaign derives case seeds, and "
                               "aircraft/ship parameters are set through aircraft_file./ship_file.)");
    // The planner edits [case] itself (name, seed, files): its keys can be set, not the table.
    if (rest == "case")
      fail_at(path_, o.origin, "cannot replace the [case] table (set its keys: case.duration_s, ...)");
  }
  o.parts = parse_path(path_, o.origin, rest);
  o.target = std::move(target);
  if (scale) {
    if (!v || !(v->is_integer() || v->is_floating_point()))
      fail_at(path_, o.origin, "a scale factor must be a number");
    o.factor = v->value<double>().value_or(1.0);
    if (!std::isfinite(o.factor)) fail_at(path_, o.origin, "a scale factor must be finite");
  } else {
    o.value = v;
  }
  return o;
}

std::vector<Override> Planner::read_overrides(const toml::table* t, const std::string& display,
                                              int line) {
  std::vector<Override> out;
  if (!t) return out;
  for (const char* what : {"set", "scale"}) {
    const toml::node* n = t->get(what);
    if (!n) continue;
    const toml::table* tab = n->as_table();
    if (!tab) fail_at(path_, {line_of(*n, line), display + "." + what}, "must be a table of dotted keys");
    std::vector<std::tuple<std::string, std::string, const toml::node*>> flat;
    flatten(*tab, "", display + "." + what, flat);
    for (auto& [key, shown, node] : flat)
      out.push_back(make_override(key, shown, line_of(*node, line), node, std::string_view(what) == "scale"));
  }
  return out;
}

void Planner::read_header(const TomlTableReader& root) {
  const TomlTableReader c = root.required_table("campaign");
  plan_.name = c.required_name("name");  // cases are "<name>/<id>": no '/', at most 64 characters
  plan_.seed = static_cast<std::uint64_t>(c.optional_int64("seed", 1, Rule::non_negative()));
  plan_.cycles_per_year = c.optional_double("cycles_per_year", 480.0, ranges::cycles_per_year());
  plan_.design_life_cycles = c.optional_double("design_life_cycles", 12000.0, ranges::design_life_cycles());
  plan_.fatigue_channels = c.optional_string("fatigue_channels", "");
  plan_.fatigue_gate = c.optional_double("fatigue_gate", 0.0, ranges::channel_magnitude());
  plan_.timeseries_channels = c.optional_string("timeseries_channels", "");
  plan_.peak_window_s = c.optional_double("peak_window_s", 0.0, ranges::duration_or_zero_s());
  plan_.peak_channels = c.optional_string("peak_channels", "");
  if (plan_.peak_window_s > 0 && plan_.peak_channels.empty())
    c.fail("peak_channels", "missing: peak_window_s needs the channels whose peaks the windows frame");
  if (plan_.peak_window_s > 0 && plan_.timeseries_channels.empty())
    c.fail("peak_window_s", "needs timeseries_channels (the channels stored in the windows)");
  for (const TomlTableReader& l : c.table_array("limit")) {
    Limit lim;
    lim.channels = l.required_string("channels");
    if (!l.has("min") && !l.has("max")) l.fail("max", "missing required key (a limit needs min or max)");
    lim.min = l.optional_double("min", lim.min, ranges::channel_value());
    lim.max = l.optional_double("max", lim.max, ranges::channel_value());
    if (lim.min > lim.max) l.fail("min", "must not exceed max");
    plan_.limits.push_back(lim);
  }
  for (const TomlTableReader& d : c.table_array("derived")) {
    DerivedChannel dc;
    dc.name = d.required_string("name");
    if (dc.name.empty() || dc.name.find_first_of("/ ,*?") != std::string::npos)
      d.fail("name", "must be a non-empty channel name without '/', ' ', ',', '*' or '?'");
    for (const auto& other : plan_.derived)
      if (other.name == dc.name) d.fail("name", "duplicate derived channel name");
    dc.unit = d.optional_string("unit", "1");
    dc.offset = d.optional_double("offset", 0.0, ranges::channel_value());
    dc.gate = d.optional_double("gate", 0.0, ranges::channel_magnitude());
    const TomlTableReader terms = d.required_table("terms");
    for (const std::string& k : terms.keys()) dc.terms.emplace_back(k, terms.required_double(k, ranges::channel_value()));
    if (dc.terms.empty()) d.fail("terms", "needs at least one \"channel\" = factor");
    dc.where = d.file() + ":" + std::to_string(d.line_of("terms")) + ": " + d.dotted("terms");
    plan_.derived.push_back(std::move(dc));
  }
  c.finish();
}

void Planner::read_template(const TomlTableReader& root) {
  if (!root.has("template")) root.fail("template", "missing required key (the case template: [template.case], [template.motion], ...)");
  const toml::node* t = raw_.get("template");
  template_ = t->as_table();
  template_line_ = line_of(*t, 1);
  if (!template_) fail_at(path_, {template_line_, "template"}, "must be a table (a case file's tables)");
  const toml::table* cs = (*template_)["case"].as_table();
  if (!cs) fail_at(path_, {template_line_, "template.case"}, "missing required table");
  if (cs->get("seed"))
    fail_at(path_, template_origin("case.seed"), "not allowed: case seeds are derived from [campaign] seed and the case id");
  const fs::path dir = fs::path(path_).parent_path();
  auto load = [&](const char* key, toml::table& out, std::string& file, std::string& hash) {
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
                       toml_string_literal(rel) + ": " + e.what());
    }
    try {
      out = toml::parse(text, file);
    } catch (const toml::parse_error& e) {
      throw InputError(file + ":" + std::to_string(e.source().begin.line) + ":" +
                       std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
    }
    hash = bytes_checksum(serialize(out));
  };
  load("aircraft", base_aircraft_, aircraft_file_, base_aircraft_hash_);
  load("ship", base_ship_, ship_file_, base_ship_hash_);
  const std::string by = " (resolved by " + fs::path(path_).filename().string() + ")";
  plan_.aircraft_virtual_path = aircraft_file_ + by;
  plan_.ship_virtual_path = ship_file_ + by;
}

Origin Planner::template_origin(const std::string& key) const {
  const toml::node* n = template_;
  std::size_t start = 0;
  while (n && start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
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
  const toml::array* raw = raw_["phase"].as_array();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const TomlTableReader& t = arr[i];
    Phase ph;
    ph.name = t.required_string("name");
    for (const auto& other : phases_)
      if (other.name == ph.name) t.fail("name", "duplicate phase name");
    ph.time_s = t.required_double("time_s", ranges::phase_time_s());
    (void)t.has("set");
    (void)t.has("scale");
    ph.overrides = read_overrides(raw->get(i)->as_table(), t.prefix(), t.line());
    phases_.push_back(std::move(ph));
  }
  if (phases_.empty()) phases_.push_back(Phase{"all", 1.0, {}});
}

void Planner::read_axes(const TomlTableReader& root) {
  const auto arr = root.table_array("axis");
  const toml::array* raw = raw_["axis"].as_array();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const TomlTableReader& t = arr[i];
    const toml::table& rt = *raw->get(i)->as_table();
    Axis ax;
    ax.line = t.line();
    ax.name = t.required_string("name");
    if (ax.name == "phase") t.fail("name", "\"phase\" is reserved (conditions on the phase use when.phase)");
    for (const auto& other : axes_)
      if (other.name == ax.name) t.fail("name", "duplicate axis name");
    const std::string key = t.optional_string("key", "");
    const bool has_values = t.has("values");
    const auto level_tables = t.table_array("levels");
    const std::string fold = t.optional_string("fold", "");
    if (!fold.empty() && fold != "port_starboard")
      t.fail("fold", "unknown value (valid values are port_starboard)");
    if (has_values == !level_tables.empty())
      t.fail(has_values ? "levels" : "values", "give either values (with p or fold) or [[axis.levels]]");
    if (has_values) {
      if (key.empty()) t.fail("key", "missing required key (values set this key)");
      const toml::array* vals = rt["values"].as_array();
      if (!vals || vals->empty()) t.fail("values", "must be a non-empty array");
      std::vector<double> p;
      if (!fold.empty()) {
        if (t.has("p")) t.fail("p", "not allowed with fold (fold computes the probabilities)");
        // Equal time at all headings 0..360 in steps of `step`: 0 and 180 stand for themselves,
        // every heading in between also for its mirror image 360 - h.
        const double step = vals->size() > 1 ? vals->get(1)->value<double>().value_or(0.0) : 0.0;
        const double n360 = step > 0 ? 360.0 / step : 0.0;
        for (std::size_t k = 0; k < vals->size(); ++k) {
          const double v = vals->get(k)->value<double>().value_or(-1.0);
          if (!(step > 0) || std::abs(v - static_cast<double>(k) * step) > 1e-9 ||
              std::abs(n360 - std::round(n360)) > 1e-9 ||
              std::abs(vals->get(vals->size() - 1)->value<double>().value_or(0.0) - 180.0) > 1e-9)
            fail_at(path_, {line_of(*vals->get(k), t.line()), t.dotted("values") + "[" + std::to_string(k) + "]"},
                    "fold = \"port_starboard\" needs values 0, step, 2 step, ..., 180 with 360/step whole");
          p.push_back((k == 0 || k + 1 == vals->size() ? 1.0 : 2.0) / std::round(n360));
        }
      } else {
        p = t.double_array("p", vals->size(), Rule::range(0.0, 1.0));
      }
      for (std::size_t k = 0; k < vals->size(); ++k) {
        const toml::node& v = *vals->get(k);
        Level lv;
        lv.name = v.is_string() ? v.value<std::string>().value_or("") : fmt_number(v.value<double>().value_or(0.0));
        lv.p = p[k];
        lv.overrides.push_back(make_override(key, t.dotted("values") + "[" + std::to_string(k) + "]",
                                             line_of(v, t.line()), &v, false));
        ax.levels.push_back(std::move(lv));
      }
    } else {
      if (t.has("p")) t.fail("p", "belongs to each level (levels[i].p) when levels are tables");
      const toml::array* rl = rt["levels"].as_array();
      for (std::size_t k = 0; k < level_tables.size(); ++k) {
        const TomlTableReader& l = level_tables[k];
        Level lv;
        lv.name = l.required_string("name");
        for (const auto& other : ax.levels)
          if (other.name == lv.name) l.fail("name", "duplicate level name");
        lv.p = l.required_double("p", Rule::range(0.0, 1.0));
        (void)l.has("set");
        (void)l.has("scale");
        const toml::table* lt = rl->get(k)->as_table();
        if (l.has("value")) {
          if (key.empty()) l.fail("value", "needs the axis key (axis." + ax.name + ".key)");
          lv.overrides.push_back(make_override(key, l.dotted("value"), l.line_of("value"), lt->get("value"), false));
        }
        for (auto& o : read_overrides(lt, l.prefix(), l.line())) lv.overrides.push_back(std::move(o));
        ax.levels.push_back(std::move(lv));
      }
    }
    double sum = 0.0;
    for (const auto& lv : ax.levels) sum += lv.p;
    if (std::abs(sum - 1.0) > 1e-9) {
      const std::string last = has_values ? t.dotted("p") : level_tables.back().dotted("p");
      const int line = has_values ? (fold.empty() ? t.line_of("p") : t.line_of("values")) : level_tables.back().line_of("p");
      throw InputError(path_ + ":" + std::to_string(line) + ": " + last + ": probabilities of axis " +
                       ax.name + " sum to " + fmt_number(sum) + ", must sum to 1 (within 1e-9)");
    }
    // when = { phase = ["recovery_1", ...], sea_state = "5" }: conditions on the phase and on
    // earlier axes (their level names); the axis applies only when all hold.
    if (t.has("when")) {
      const toml::node* wn = rt.get("when");
      const toml::table* w = wn->as_table();
      if (!w) t.fail("when", "must be a table {axis = level or [levels]}");
      for (const auto& [k, node] : *w) {
        const std::string ref(k.str());
        const Origin o{line_of(node, t.line()), t.dotted("when") + "." + ref};
        Condition cond;
        std::vector<std::string> names;
        if (ref == "phase") {
          cond.axis = -1;
          for (const auto& ph : phases_) names.push_back(ph.name);
        } else {
          auto it = std::find_if(axes_.begin(), axes_.end(), [&](const Axis& a) { return a.name == ref; });
          if (it == axes_.end()) {
            std::string valid = "phase";
            for (const auto& a : axes_) valid += ", " + a.name;
            fail_at(path_, o, "unknown axis (a condition refers to the phase or an earlier axis: " + valid + ")");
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
                                                  : fmt_number(e->value<double>().value_or(NAN));
          auto li = std::find(names.begin(), names.end(), want);
          if (li == names.end()) {
            std::string valid;
            for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
            fail_at(path_, o, "\"" + want + "\": no such level (valid values are " + valid + ")");
          }
          cond.levels.push_back(static_cast<int>(li - names.begin()));
        }
        if (!ax.when_text.empty()) ax.when_text += " and ";
        ax.when_text += ref + " in {";
        for (std::size_t q = 0; q < cond.levels.size(); ++q) ax.when_text += (q ? "," : "") + names[static_cast<std::size_t>(cond.levels[q])];
        ax.when_text += "}";
        ax.when.push_back(std::move(cond));
      }
    }
    axes_.push_back(std::move(ax));
  }
}

// Walks to the parent table of the override's last element, creating tables when setting.
void Planner::apply(toml::table& root, const Override& o) {
  toml::table* t = &root;
  auto fail = [&](const std::string& what) { fail_at(path_, o.origin, what); };
  for (std::size_t i = 0; i + 1 <= o.parts.size(); ++i) {
    const PathPart& p = o.parts[i];
    const bool last = i + 1 == o.parts.size();
    if (p.index >= 0) {
      toml::array* a = t->get(p.key) ? t->get(p.key)->as_array() : nullptr;
      if (!a) fail("'" + p.key + "' is not an array of tables in the " + std::string(o.file == 1 ? "aircraft" : o.file == 2 ? "ship" : "case") + " file");
      if (static_cast<std::size_t>(p.index) >= a->size())
        fail("index " + std::to_string(p.index) + " out of range ('" + p.key + "' has " + std::to_string(a->size()) + " entries)");
      toml::node* e = a->get(static_cast<std::size_t>(p.index));
      if (last) {
        if (o.scale) fail("cannot scale a table");
        o.value->visit([&](auto&& v) { a->replace(a->cbegin() + p.index, v); });
        return;
      }
      t = e->as_table();
      if (!t) fail("'" + p.key + "[" + std::to_string(p.index) + "]' is not a table");
      continue;
    }
    if (last) {
      if (o.scale) {
        toml::node* n = t->get(p.key);
        if (!n) fail("cannot scale '" + o.target + "': not set in the template or file");
        if (!(n->is_integer() || n->is_floating_point())) fail("cannot scale '" + o.target + "': not a number");
        t->insert_or_assign(p.key, n->value<double>().value_or(0.0) * o.factor);
      } else {
        o.value->visit([&](auto&& v) { t->insert_or_assign(p.key, v); });
      }
      return;
    }
    toml::node* n = t->get(p.key);
    if (!n) {
      if (o.scale) fail("cannot scale '" + o.target + "': not set in the template or file");
      t->insert_or_assign(p.key, toml::table{});
      n = t->get(p.key);
    }
    t = n->as_table();
    if (!t) fail("'" + p.key + "' is not a table");
  }
}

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
    plan_.axes[axis].active++;
    expand(axis + 1, chosen, p * ax.levels[l].p, phase);
  }
  chosen[axis] = -1;
}

void Planner::resolve(const std::vector<int>& chosen, double p, std::size_t phase) {
  toml::table cas = *template_;
  std::optional<toml::table> air, ship;
  std::map<std::string, Origin> origins;
  std::vector<const Override*> applied;
  auto apply_all = [&](const std::vector<Override>& list) {
    for (const Override& o : list) {
      applied.push_back(&o);
      if (auto it = origins.find(o.target); it != origins.end())
        fail_at(path_, o.origin, "contradicts " + it->second.display + " (line " +
                                     std::to_string(it->second.line) + "): both set " + o.target +
                                     " in one case; make their conditions exclusive");
      origins[o.target] = o.origin;
      if (o.file == 1 && !air) air = base_aircraft_;
      if (o.file == 2 && !ship) ship = base_ship_;
      apply(o.file == 0 ? cas : o.file == 1 ? *air : *ship, o);
    }
  };
  apply_all(phases_[phase].overrides);
  for (std::size_t a = 0; a < axes_.size(); ++a)
    if (chosen[a] >= 0) apply_all(axes_[a].levels[static_cast<std::size_t>(chosen[a])].overrides);

  const std::string air_text = air ? serialize(*air) : std::string();
  const std::string ship_text = ship ? serialize(*ship) : std::string();
  toml::table& c = *cas["case"].as_table();
  const toml::node* original_air = c.get("aircraft");
  const toml::node* original_ship = c.get("ship");
  const std::string air_rel = original_air->value<std::string>().value_or("");
  const std::string ship_rel = original_ship->value<std::string>().value_or("");
  c.insert_or_assign("aircraft", air ? bytes_checksum(air_text) : base_aircraft_hash_);
  c.insert_or_assign("ship", ship ? bytes_checksum(ship_text) : base_ship_hash_);
  c.erase("name");
  const std::uint64_t id = fnv1a64("seed=" + std::to_string(plan_.seed) + "\nmodel_revision=" +
                                       std::to_string(core::kModelRevision) + "\n",
                                   fnv1a64(serialize(cas)));
  const std::string id_hex = hex16(id);
  const std::uint64_t wave_seed = derive_wave_seed(plan_.seed, id);
  const Phase& ph = phases_[phase];
  const double weight = p * ph.time_s;  // normalised by the total phase time at the end
  plan_.phases[phase].p_sum += p;
  plan_.phases[phase].combinations++;
  plan_.combinations++;

  if (auto it = by_id_.find(id_hex); it != by_id_.end()) {
    PlannedCase& pc = plan_.cases[it->second];
    pc.weight += weight;
    pc.exposure_s_per_cycle += weight;
    pc.combinations++;
    if (("+" + pc.phases + "+").find("+" + ph.name + "+") == std::string::npos) pc.phases += "+" + ph.name;
    return;
  }
  c.insert_or_assign("name", plan_.name + "/" + id_hex);
  c.insert_or_assign("seed", static_cast<std::int64_t>(wave_seed));
  c.insert_or_assign("aircraft", air ? std::string(kAircraftPlaceholder) : air_rel);
  c.insert_or_assign("ship", ship ? std::string(kShipPlaceholder) : ship_rel);
  PlannedCase pc;
  pc.id = id_hex;
  pc.wave_seed = wave_seed;
  pc.weight = weight;
  pc.exposure_s_per_cycle = weight;
  pc.combinations = 1;
  pc.phases = ph.name;
  for (std::size_t a = 0; a < axes_.size(); ++a)
    pc.levels.push_back(chosen[a] < 0 ? "-" : axes_[a].levels[static_cast<std::size_t>(chosen[a])].name);
  pc.duration_s = c["duration_s"].value<double>().value_or(0.0);
  pc.ramp_s = c["ramp_s"].value<double>().value_or(20.0);
  pc.case_text = serialize(cas);
  auto intern = [&](const std::string& text) {
    auto [it, fresh] = file_index_.emplace(text, static_cast<int>(plan_.resolved_files.size()));
    if (fresh) plan_.resolved_files.push_back(text);
    return it->second;
  };
  if (air) pc.aircraft_text = intern(air_text);
  if (ship) pc.ship_text = intern(ship_text);

  // Validate a covering set: the first case of every phase and of every level.
  bool fresh = !phase_validated_[phase];
  for (std::size_t a = 0; a < axes_.size(); ++a)
    if (chosen[a] >= 0 && !level_validated_[a][static_cast<std::size_t>(chosen[a])]) fresh = true;
  if (options_.validate && fresh) {
    validate_case(pc.case_text, air_text, ship_text, origins);
    phase_validated_[phase] = true;
    for (std::size_t a = 0; a < axes_.size(); ++a)
      if (chosen[a] >= 0) level_validated_[a][static_cast<std::size_t>(chosen[a])] = true;
  }
  if (options_.validate && !template_checked_) {
    validate_template_values(applied, air_text, ship_text);
    template_checked_ = true;
  }
  by_id_.emplace(id_hex, plan_.cases.size());
  plan_.cases.push_back(std::move(pc));
}

// True if the template itself gives the value that case-file override `o` replaces.
bool Planner::template_sets(const Override& o) const {
  if (o.file != 0) return false;
  const toml::node* n = template_;
  for (const PathPart& p : o.parts) {
    const toml::table* t = n ? n->as_table() : nullptr;
    n = t ? t->get(p.key) : nullptr;
    if (n && p.index >= 0) {
      const toml::array* a = n->as_array();
      n = a && static_cast<std::size_t>(p.index) < a->size() ? a->get(static_cast<std::size_t>(p.index)) : nullptr;
    }
    if (!n) return false;
  }
  return true;
}

// A template value that every phase or level replaces reaches no case, so the covering set
// never reads it; it is still a number in the file, and a wrong one (NaN, 1e308) is bad input.
// The first case is read again with the template's own values where it has them (the
// overrides only where it has none): an error names the template's line.
void Planner::validate_template_values(const std::vector<const Override*>& applied,
                                       const std::string& air_text, const std::string& ship_text) {
  toml::table cas = *template_;
  bool shadowed = false;
  std::map<std::string, Origin> origins;
  for (const Override* o : applied) {
    if (template_sets(*o)) {
      shadowed = true;
      continue;
    }
    if (o->file == 0) {
      apply(cas, *o);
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
  validate_case(serialize(cas), air_text, ship_text, origins);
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
  const std::string key = msg.substr(pos, end - pos);
  const std::string rest = msg.substr(end);
  Origin o;
  if (auto it = origins.find(prefix + key); it != origins.end())
    o = it->second;
  else if (prefix.empty())
    o = template_origin(key);
  else
    return msg;  // an aircraft/ship file value not overridden: the file's own line is right
  return path_ + ":" + std::to_string(o.line) + ": " + o.display + rest;
}

void Planner::validate_case(const std::string& case_text, const std::string& air_text,
                            const std::string& ship_text,
                            const std::map<std::string, Origin>& origins) {
  ResolvedFiles resolved;
  if (!air_text.empty()) resolved.aircraft = &air_text, resolved.aircraft_path = plan_.aircraft_virtual_path;
  if (!ship_text.empty()) resolved.ship = &ship_text, resolved.ship_path = plan_.ship_virtual_path;
  try {
    const TomlDocument doc = TomlDocument::parse_string(case_text, plan_.case_virtual_path);
    const TomlTableReader root = doc.root();
    const CaseSpec spec = read_case(root, resolved);
    root.finish();
    if (!plan_.derived.empty() && !derived_checked_) {
      // The channel registry exists only once the model is built: check the terms once.
      const PreparedCase pc = prepare_case(spec);
      const auto& reg = pc.simulation->channels();
      for (const auto& d : plan_.derived) {
        if (reg.find(d.name) >= 0)
          throw InputError(d.where + ": derived channel '" + d.name + "' has the name of a model channel");
        for (const auto& [ch, f] : d.terms)
          if (reg.find(ch) < 0)
            throw InputError(d.where + ".\"" + ch + "\": unknown channel (`dicamp simulate CASE --list-channels` lists them)");
      }
      derived_checked_ = true;
    }
  } catch (const InputError& e) {
    std::string m = map_error(e.what(), plan_.case_virtual_path, "", origins);
    if (resolved.aircraft) m = map_error(m, resolved.aircraft_path, std::string(kAircraftPrefix), origins);
    if (resolved.ship) m = map_error(m, resolved.ship_path, std::string(kShipPrefix), origins);
    throw InputError(m);
  }
}

CampaignPlan Planner::run() {
  plan_.path = std::filesystem::absolute(path_).lexically_normal().string();  // the store records it; post re-plans from it
  plan_.config_text = read_input_file(path_);
  plan_.config_hash = bytes_checksum(plan_.config_text);
  const fs::path p(path_);
  plan_.case_virtual_path = (p.parent_path() / (p.stem().string() + ".case.toml")).string();
  const TomlDocument doc = TomlDocument::parse_string(plan_.config_text, path_);
  raw_ = toml::parse(plan_.config_text, path_);
  const TomlTableReader root = doc.root();
  read_header(root);
  read_template(root);
  read_phases(root);
  read_axes(root);
  root.finish();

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
    level_validated_.emplace_back(ax.levels.size(), false);
  }
  phase_validated_.assign(phases_.size(), false);
  std::vector<int> chosen(axes_.size(), -1);
  std::size_t n = 0;
  for (std::size_t ph = 0; ph < phases_.size(); ++ph)
    if (!count(0, chosen, ph, n))
      throw InputError(path_ + ":" + std::to_string(axes_.empty() ? 1 : axes_.back().line) + ": axis[" +
                       std::to_string(axes_.size() - 1) + "]: the phases and axes multiply to more than " +
                       std::to_string(kMaxCombinations) + " combinations (split the campaign)");
  for (std::size_t ph = 0; ph < phases_.size(); ++ph) expand(0, chosen, 1.0, ph);
  for (auto& c : plan_.cases) {
    c.weight /= total_time;  // (product of p) x time share
  }
  std::sort(plan_.cases.begin(), plan_.cases.end(),
            [](const PlannedCase& a, const PlannedCase& b) { return a.id < b.id; });
  return std::move(plan_);
}

}  // namespace

double CampaignPlan::simulated_s() const {
  double s = 0.0;
  for (const auto& c : cases) s += c.duration_s + c.ramp_s;
  return s;
}

CampaignPlan plan_campaign(const std::string& path, const PlanOptions& options) {
  try {
    return Planner(path, options).run();
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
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
  if (slash == std::string::npos || !number(sv.substr(0, slash), s.index) || !number(sv.substr(slash + 1), s.count) ||
      s.count < 1 || s.count > 100000 || s.index >= s.count)
    throw InputError("--shard " + spec + ": expected I/N with 0 <= I < N <= 100000 (e.g. $SLURM_ARRAY_TASK_ID/8)");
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

ResolvedFiles resolved_files_of(const CampaignPlan& plan, const PlannedCase& c) {
  ResolvedFiles r;
  if (c.aircraft_text >= 0) {
    r.aircraft = &plan.resolved_files[static_cast<std::size_t>(c.aircraft_text)];
    r.aircraft_path = plan.aircraft_virtual_path;
  }
  if (c.ship_text >= 0) {
    r.ship = &plan.resolved_files[static_cast<std::size_t>(c.ship_text)];
    r.ship_path = plan.ship_virtual_path;
  }
  return r;
}

CaseSpec read_planned_case(const CampaignPlan& plan, const PlannedCase& c) {
  const TomlDocument doc = TomlDocument::parse_string(c.case_text, plan.case_virtual_path);
  const TomlTableReader root = doc.root();
  CaseSpec spec = read_case(root, resolved_files_of(plan, c));
  root.finish();
  return spec;
}

std::uint64_t derive_wave_seed(std::uint64_t campaign_seed, std::uint64_t id) {
  std::uint64_t z = campaign_seed ^ (id * 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return z >> 2;
}

}  // namespace dicamp::campaign
