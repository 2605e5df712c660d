// post.toml: the strict loader of PostConfig (README "Post-processing").
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "campaign/config/param_csv.hpp"
#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/post/post.hpp"
#include "campaign/post/post_groups.hpp"
#include "campaign/post/post_params.hpp"
#include "campaign/post/sn_library.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;

// A postproc validate() message "prefix.key[2] = v: rule" raised at the line of `key` in `t`.
[[noreturn]] void fail_validation(const TomlTableReader& t, const std::string& message) {
  std::string key;
  const std::string prefix = t.prefix().empty() ? "" : t.prefix() + ".";
  if (message.rfind(prefix, 0) == 0) {
    const std::size_t b = prefix.size();
    const std::size_t e = message.find_first_of(".[ :=", b);
    key = message.substr(b, e == std::string::npos ? std::string::npos : e - b);
  }
  throw InputError(t.file() + ":" + std::to_string(key.empty() ? t.line() : t.line_of(key)) + ": " +
                   message);
}

void check(const TomlTableReader& t, const std::optional<std::string>& error) {
  if (error) fail_validation(t, *error);
}

std::string where(const TomlTableReader& t, std::string_view key) {
  return t.file() + ":" + std::to_string(t.line_of(key)) + ": " + t.dotted(key);
}

// A matrix of at most kMaxMatrixCells cells (8 MB of doubles; a spectrum holds up to six:
// range-mean and from-to, per year and per design life, and a case's copy); the bins' and the
// headings' own bounds are in their descriptions (post_params.hpp).
constexpr std::int64_t kMaxMatrixCells = 1000000;
constexpr std::size_t kMaxNameLength = 64;

BinSpec read_bins(const TomlTableReader& parent, std::string_view key) {
  const TomlTableReader b = parent.required_table(key);
  BinSpec s;
  read_described(b, s);
  if (!(s.hi > s.lo)) b.fail("hi", "must be > lo");
  return s;
}

void check_cells(const TomlTableReader& t, std::string_view key, const BinSpec& rows,
                 const BinSpec& cols) {
  const std::int64_t cells = static_cast<std::int64_t>(rows.n) * cols.n;
  if (cells > kMaxMatrixCells)
    t.fail(key, "= " + std::to_string(rows.n) + " x " + std::to_string(cols.n) + " = " +
                    std::to_string(cells) + " cells: at most " + std::to_string(kMaxMatrixCells) +
                    " cells per matrix (8 MB)");
}

// A name as text a terminal shows: control characters (NUL included) as \xNN, cut at 80.
std::string printable(const std::string& name) {
  std::string out;
  for (unsigned char c : name.substr(0, 80)) {
    if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else {
      out += static_cast<char>(c);
    }
  }
  return name.size() > 80 ? out + "..." : out;
}

// Output names (polar, envelope, hotspot, S-N curve) become file names: one rule for all,
// letters, digits, '_', '-' and '.', not starting with '.', at most 64 characters, so that two
// names never map to one file and none leaves the output folder.
void check_output_name(const TomlTableReader& t, std::string_view key, const std::string& name) {
  const bool chars_ok = std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
  if (name.empty() || name.size() > kMaxNameLength || name.front() == '.' || !chars_ok) {
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on the chained operator+.
    std::string msg = "\"";
    msg += printable(name);
    msg +=
        "\": a name must be 1-64 letters, digits, '_', '-' or '.', not starting with '.' (it names "
        "output files)";
    t.fail(key, msg);
  }
}

template <class T>
void check_unique(const TomlTableReader& t, std::string_view key, const std::vector<T>& earlier,
                  const std::string& value, const char* what) {
  for (const auto& o : earlier)
    if (o.name == value) t.fail(key, "\"" + value + "\": duplicate " + what + " name");
}

HeadingGrid read_headings(const TomlTableReader& t) {
  HeadingGrid g;
  read_described(t, g);
  if (auto e = validate(g, t.dotted("heading_step_deg")))
    t.fail("heading_step_deg", "must divide 360");
  return g;
}

// The library entry of `name`, or the failure at `key` listing the valid names.
const SnLibraryEntry& library_entry(const TomlTableReader& t, std::string_view key,
                                    const std::string& name) {
  const SnLibraryEntry* e = find_library_curve(name);
  if (e == nullptr) {
    const std::string prefix = name.substr(0, name.find(':') + 1);
    t.fail(key, "\"" + name + "\": no such library curve (" + prefix +
                    " has: " + library_names(prefix) + ")");
  }
  return *e;
}

SnCurve read_library_sn(const TomlTableReader& t) {
  LibrarySnParams p;
  read_described(t, p);
  if (!is_library_name(p.curve))
    t.fail("curve", "\"" + p.curve + "\": a library name starts with DNV-RP-C203: or EN1993-1-9:");
  const SnLibraryEntry& e = library_entry(t, "curve", p.curve);
  if (e.detail_category && p.thickness_m > 0.0)
    t.fail("thickness_m",
           "EN 1993-1-9 curves have no general thickness effect here: give modifiers.size "
           "(the detail's k_s)");
  return make_library_curve(e, 1e3 * p.thickness_m);  // the standard's t in mm
}

// form = "table": the points as arrays, or the columns of their CSV file (named at the file's
// line, then at the row's).
SnTableParams read_table_sn(const TomlTableReader& t, const SnTailParams& tail) {
  SnTablePoints pts;
  read_described(t, pts);
  SnTableParams p;
  p.tail = tail;
  if (pts.file.empty()) {
    if (!t.has("stress_pa")) t.fail("stress_pa", "missing required key (or give file)");
    if (!t.has("cycles")) t.fail("cycles", "missing required key (or give file)");
    p.stress_pa = std::move(pts.stress_pa);
    p.cycles = std::move(pts.cycles);
    check(t, validate(p, t.prefix()));
    return p;
  }
  if (t.has("stress_pa") || t.has("cycles"))
    t.fail("file", "give either file or the arrays stress_pa and cycles");
  try {
    CsvColumns in(read_numeric_csv(pts.file));
    describe(in, pts);
  } catch (const InputError& e) {
    t.fail("file", e.what());
  }
  p.stress_pa = std::move(pts.stress_pa);
  p.cycles = std::move(pts.cycles);
  if (auto e = validate(p, t.prefix())) t.fail("file", pts.file + ": " + *e);
  return p;
}

PostSnCurve read_sn(const TomlTableReader& t) {
  PostSnCurve c;
  SnCurveHeader header;
  read_described(t, header);
  c.name = header.name;
  SnTailParams tail;
  read_described(t, tail);
  if (header.form == SnForm::basquin) {
    BasquinParams p;
    read_described(t, p);
    BasquinArrays arrays;
    read_described(t, arrays);
    p.slopes = std::move(arrays.slopes);
    p.knee_cycles = std::move(arrays.knee_cycles);
    p.tail = tail;
    check(t, validate(p, t.prefix()));
    c.curve = make_sn_curve(p);
  } else if (header.form == SnForm::table) {
    c.curve = make_sn_curve(read_table_sn(t, tail));
  } else {
    c.curve = read_library_sn(t);
  }
  if (const auto m = t.optional_table("modifiers")) {
    read_described(*m, c.modifiers);
    check(*m, validate(c.modifiers, m->prefix()));
  }
  return c;
}

void read_post_table(const TomlTableReader& p, PostConfig& cfg) {
  PostTableParams k;
  read_described(p, k);
  cfg.residual = k.residual;
  cfg.method = k.method;
  if (p.has("cycles_per_year")) cfg.cycles_per_year = k.cycles_per_year;
  if (p.has("design_life_cycles")) cfg.design_life_cycles = k.design_life_cycles;
  cfg.worst_cases = k.worst_cases;
}

PostSpectrum read_spectrum(const TomlTableReader& t, const PostConfig& cfg) {
  PostSpectrum s;
  SpectrumChannel k;
  read_described(t, k);
  s.channel = k.channel;
  s.where = where(t, "channel");
  for (const auto& o : cfg.spectra)
    if (o.channel == s.channel)
      t.fail("channel", "\"" + s.channel + "\": a second [[spectrum]] of this channel");
  s.range = read_bins(t, "range_bins");
  s.mean = read_bins(t, "mean_bins");
  check_cells(t, "mean_bins", s.range, s.mean);
  if (t.has("from_to_bins")) {
    s.levels = read_bins(t, "from_to_bins");
    check_cells(t, "from_to_bins", *s.levels, *s.levels);
  }
  return s;
}

PostHotspot read_hotspot(const TomlTableReader& t, PostConfig& cfg) {
  PostHotspot h;
  // The name's own checks come before the other keys' rules, as before the description (it
  // reads the name again, to the same value).
  h.name = t.required_string("name");
  check_output_name(t, "name", h.name);
  check_unique(t, "name", cfg.hotspots, h.name, "hotspot");
  read_described(t, h);
  h.where = where(t, "channel");
  if (h.pa_per_unit == 0.0) t.fail("pa_per_unit", "must not be 0");
  bool found = false;
  for (std::size_t k = 0; k < cfg.sn_curves.size(); ++k)
    if (cfg.sn_curves[k].name == h.sn_curve) h.sn = k, found = true;
  if (!found && is_library_name(h.sn_curve)) {
    // A library curve named directly: added once, under its name, without modifiers.
    PostSnCurve c;
    c.name = h.sn_curve;
    c.curve = make_library_curve(library_entry(t, "sn_curve", h.sn_curve));
    h.sn = cfg.sn_curves.size();
    cfg.sn_curves.push_back(std::move(c));
    found = true;
  }
  if (!found) {
    std::string names;
    for (const auto& c : cfg.sn_curves) names += (names.empty() ? "" : ", ") + c.name;
    t.fail("sn_curve", "unknown S-N curve (defined: " + (names.empty() ? "none" : names) + ")");
  }
  const TomlTableReader m = t.required_table("mean_stress");
  read_described(m, h.mean_stress);
  check(m, validate(h.mean_stress, m.prefix()));
  if (const auto d = t.optional_table("del")) {
    DamageEquivalentParams p;
    read_described(*d, p);
    h.del = p;
  }
  return h;
}

PostPolar read_polar(const TomlTableReader& t, const PostConfig& cfg) {
  PostPolar p;
  PolarKeys k;
  read_described(t, k);
  p.channel = k.channel;
  p.where = where(t, "channel");
  p.name = k.name.value_or(p.channel);
  check_output_name(t, k.name ? "name" : "channel", p.name);
  check_unique(t, k.name ? "name" : "channel", cfg.polars, p.name, "polar");
  p.statistic = k.statistic;
  p.headings = read_headings(t);
  return p;
}

PostEnvelope read_envelope(const TomlTableReader& t, const PostConfig& cfg) {
  PostEnvelope e;
  EnvelopeTarget target;
  read_described(t, target);
  e.name = target.name;
  check_output_name(t, "name", e.name);
  check_unique(t, "name", cfg.envelopes, e.name, "envelope");
  if (target.event.has_value() == target.channel.has_value())
    t.fail("event", "give exactly one of event or channel");
  if (target.event) {
    e.event = *target.event;
    e.where = where(t, "event");
  } else {
    e.channel = *target.channel;
    e.where = where(t, "channel");
    EnvelopeLimit limit;
    read_described(t, limit);
    e.statistic = limit.statistic;
    e.allowable = limit.allowable;
  }
  EnvelopeGridKeys k;
  read_described(t, k);
  e.axes = k.form.axes;
  e.margin = k.form.margin;
  const bool wind = e.axes == EnvelopeAxes::wind_over_deck;
  e.headings = wind ? k.wind_dirs : k.form.headings;
  e.headings.mirror = k.form.headings.mirror;
  e.speeds = wind ? k.wind_speeds : k.form.speeds;
  const char* step_key = wind ? "wind_dir_step_deg" : "heading_step_deg";
  if (validate(e.headings, t.dotted(step_key))) t.fail(step_key, "must divide 360");
  if (!k.group_by.empty()) {
    e.group_by = split_group_by(k.group_by);
    e.group_by_where = where(t, "group_by");
    for (std::size_t i = 0; i < e.group_by.size(); ++i)
      if (e.group_by[i].empty() ||
          std::find(e.group_by.begin(), e.group_by.begin() + static_cast<long>(i), e.group_by[i]) !=
              e.group_by.begin() + static_cast<long>(i))
        t.fail("group_by", "an empty or repeated axis name");
  }
  if (wind && t.has("deck_limits")) {
    e.deck_limits = t.path_relative_to_file("deck_limits");
    e.deck_limits_where = where(t, "deck_limits");
    try {
      e.deck_limit_rows = read_deck_limits(e.deck_limits);
      const std::string dir = e.deck_limits.substr(0, e.deck_limits.find_last_of('/') + 1);
      e.calm_boundary = read_calm_deck_boundary(dir + "deck_boundary.csv");
    } catch (const InputError& x) {
      t.fail("deck_limits", x.what());
    }
  }
  if (e.margin && !e.event.empty())
    t.fail("margin", "an event has no margin: give a channel and its allowable");
  return e;
}

}  // namespace

PostConfig read_post_config(const std::string& path) {
  PostConfig cfg;
  cfg.path = path;
  cfg.text = read_input_file(path);
  const TomlDocument doc = TomlDocument::parse_string(cfg.text, path);
  const TomlTableReader root = doc.root();
  if (const auto p = root.optional_table("post")) read_post_table(*p, cfg);
  for (const TomlTableReader& t : root.table_array("spectrum"))
    cfg.spectra.push_back(read_spectrum(t, cfg));
  for (const TomlTableReader& t : root.table_array("sn_curve")) {
    PostSnCurve c = read_sn(t);
    check_output_name(t, "name", c.name);
    check_unique(t, "name", cfg.sn_curves, c.name, "S-N curve");
    cfg.sn_curves.push_back(std::move(c));
  }
  for (const TomlTableReader& t : root.table_array("hotspot"))
    cfg.hotspots.push_back(read_hotspot(t, cfg));
  for (const TomlTableReader& t : root.table_array("polar"))
    cfg.polars.push_back(read_polar(t, cfg));
  for (const TomlTableReader& t : root.table_array("envelope"))
    cfg.envelopes.push_back(read_envelope(t, cfg));
  root.finish();
  if (cfg.spectra.empty() && cfg.hotspots.empty() && cfg.polars.empty() && cfg.envelopes.empty())
    throw InputError(
        path + ":1: nothing to do (give [[spectrum]], [[hotspot]], [[polar]] or [[envelope]])");
  return cfg;
}

}  // namespace dicamp::campaign
