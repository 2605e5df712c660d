// post.toml: the strict loader of PostConfig (README "Post-processing").
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/post/post.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;

constexpr std::array kResidualNames{
    std::pair<std::string_view, ResidualMode>{"half_cycles", ResidualMode::half_cycles},
    std::pair<std::string_view, ResidualMode>{"repeat", ResidualMode::repeat}};
constexpr std::array kRuleNames{
    std::pair<std::string_view, MeanStressRule>{"none", MeanStressRule::none},
    std::pair<std::string_view, MeanStressRule>{"soderberg", MeanStressRule::soderberg},
    std::pair<std::string_view, MeanStressRule>{"goodman", MeanStressRule::goodman},
    std::pair<std::string_view, MeanStressRule>{"gerber", MeanStressRule::gerber}};
constexpr std::array kCompressiveNames{
    std::pair<std::string_view, CompressiveMean>{"ignore", CompressiveMean::ignore},
    std::pair<std::string_view, CompressiveMean>{"apply", CompressiveMean::apply}};
constexpr std::array kTailNames{
    std::pair<std::string_view, SnTail>{"extrapolate", SnTail::extrapolate},
    std::pair<std::string_view, SnTail>{"endurance_limit", SnTail::endurance_limit},
    std::pair<std::string_view, SnTail>{"cutoff", SnTail::cutoff}};
constexpr std::array kJoinNames{
    std::pair<std::string_view, LifeReductionJoin>{"fade", LifeReductionJoin::fade},
    std::pair<std::string_view, LifeReductionJoin>{"step", LifeReductionJoin::step}};
constexpr std::array kStatisticNames{
    std::pair<std::string_view, PeakStatistic>{"peak", PeakStatistic::peak},
    std::pair<std::string_view, PeakStatistic>{"max", PeakStatistic::max},
    std::pair<std::string_view, PeakStatistic>{"min", PeakStatistic::min}};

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

// Bounds that keep a post.toml's memory and output count finite and stated (README
// "Post-processing"): a matrix of at most kMaxMatrixCells cells (8 MB of doubles; a spectrum
// holds up to six: range-mean and from-to, per year and per design life, and a case's copy),
// headings every 0.5 deg at the finest.
constexpr std::int64_t kMaxBins = 10000;
constexpr std::int64_t kMaxMatrixCells = 1000000;
constexpr double kMinHeadingStepDeg = 0.5;
constexpr std::size_t kMaxNameLength = 64;

BinSpec read_bins(const TomlTableReader& parent, std::string_view key) {
  const TomlTableReader b = parent.required_table(key);
  BinSpec s;
  s.lo = b.required_double("lo", ranges::channel_value());
  s.hi = b.required_double("hi", ranges::channel_value());
  s.n = static_cast<int>(b.required_int64("n", Rule::range(1, kMaxBins)));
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
  g.step_deg = t.optional_double("heading_step_deg", 15.0, Rule::range(kMinHeadingStepDeg, 180.0));
  g.mirror = t.optional_bool("mirror", true);
  if (auto e = validate(g, t.dotted("heading_step_deg")))
    t.fail("heading_step_deg", "must divide 360");
  return g;
}

PostSnCurve read_sn(const TomlTableReader& t) {
  PostSnCurve c;
  c.name = t.required_string("name");
  const std::string form = t.required_string("form");
  SnTailParams tail;
  tail.kind = t.optional_enum("tail", SnTail::extrapolate, kTailNames);
  tail.endurance_stress_pa =
      t.optional_double("endurance_stress_pa", 0.0, ranges::stress_or_zero_pa());
  tail.cutoff_cycles = t.optional_double("cutoff_cycles", 0.0, ranges::sn_cycles_or_zero());
  if (form == "basquin") {
    BasquinParams p;
    p.stress_pa = t.required_double("stress_pa", ranges::stress_pa());
    p.cycles = t.required_double("cycles", ranges::sn_cycles());
    p.slopes = t.double_array("slopes", 0, ranges::sn_slope());
    p.knee_cycles = t.has("knee_cycles") ? t.double_array("knee_cycles", 0, ranges::sn_cycles())
                                         : std::vector<double>{};
    p.tail = tail;
    check(t, validate(p, t.prefix()));
    c.curve = make_sn_curve(p);
  } else if (form == "table") {
    SnTableParams p;
    p.tail = tail;
    if (t.has("file")) {
      const std::string file = t.path_relative_to_file("file");
      const CsvTable csv = read_numeric_csv(file);
      const int s = csv.column("stress_pa"), n = csv.column("cycles");
      if (s < 0 || n < 0) t.fail("file", "the table needs columns stress_pa and cycles");
      for (const auto& row : csv.rows) {
        p.stress_pa.push_back(row[static_cast<std::size_t>(s)]);
        p.cycles.push_back(row[static_cast<std::size_t>(n)]);
      }
      if (auto e = validate(p, t.prefix())) t.fail("file", file + ": " + *e);
    } else {
      p.stress_pa = t.double_array("stress_pa", 0, ranges::stress_pa());
      p.cycles = t.double_array("cycles", 0, ranges::sn_cycles());
      check(t, validate(p, t.prefix()));
    }
    c.curve = make_sn_curve(p);
  } else {
    t.fail("form", "unknown value (valid values are basquin, table)");
  }
  if (const auto m = t.optional_table("modifiers")) {
    SnModifiers& d = c.modifiers;
    d.surface = m->optional_double("surface", 1.0, ranges::fatigue_factor());
    d.size = m->optional_double("size", 1.0, ranges::fatigue_factor());
    d.impact = m->optional_double("impact", 1.0, ranges::fatigue_factor());
    d.reliability = m->optional_double("reliability", 1.0, ranges::fatigue_factor());
    d.temperature = m->optional_double("temperature", 1.0, ranges::fatigue_factor());
    d.corrosion = m->optional_double("corrosion", 1.0, ranges::fatigue_factor());
    d.flaw = m->optional_double("flaw", 1.0, ranges::fatigue_factor());
    d.life_reduction = m->optional_double("life_reduction", 1.0, ranges::fatigue_factor());
    d.life_reduction_below_cycles =
        m->optional_double("life_reduction_below_cycles", 1e4, ranges::sn_cycles());
    d.join = m->optional_enum("join", LifeReductionJoin::fade, kJoinNames);
    check(*m, validate(d, m->prefix()));
  }
  return c;
}

void read_post_table(const TomlTableReader& p, PostConfig& cfg) {
  cfg.residual = p.optional_enum("residual", ResidualMode::half_cycles, kResidualNames);
  if (p.has("cycles_per_year"))
    cfg.cycles_per_year = p.required_double("cycles_per_year", ranges::cycles_per_year());
  if (p.has("design_life_cycles"))
    cfg.design_life_cycles = p.required_double("design_life_cycles", ranges::design_life_cycles());
  cfg.worst_cases = static_cast<int>(p.optional_int64("worst_cases", 10, Rule::range(0, 10000)));
}

PostSpectrum read_spectrum(const TomlTableReader& t, const PostConfig& cfg) {
  PostSpectrum s;
  s.channel = t.required_string("channel");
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

PostHotspot read_hotspot(const TomlTableReader& t, const PostConfig& cfg) {
  PostHotspot h;
  h.name = t.required_string("name");
  check_output_name(t, "name", h.name);
  check_unique(t, "name", cfg.hotspots, h.name, "hotspot");
  h.channel = t.required_string("channel");
  h.where = where(t, "channel");
  h.pa_per_unit = t.optional_double("pa_per_unit", 1.0, ranges::stress_factor());
  h.offset_pa = t.optional_double("offset_pa", 0.0, ranges::stress_offset_pa());
  if (h.pa_per_unit == 0.0) t.fail("pa_per_unit", "must not be 0");
  const std::string sn = t.required_string("sn_curve");
  bool found = false;
  for (std::size_t k = 0; k < cfg.sn_curves.size(); ++k)
    if (cfg.sn_curves[k].name == sn) h.sn = k, found = true;
  if (!found) {
    std::string names;
    for (const auto& c : cfg.sn_curves) names += (names.empty() ? "" : ", ") + c.name;
    t.fail("sn_curve", "unknown S-N curve (defined: " + (names.empty() ? "none" : names) + ")");
  }
  const TomlTableReader m = t.required_table("mean_stress");
  h.mean_stress.rule = m.required_enum("rule", kRuleNames);
  h.mean_stress.yield_pa = m.optional_double("yield_pa", 0.0, ranges::stress_or_zero_pa());
  h.mean_stress.ultimate_pa = m.optional_double("ultimate_pa", 0.0, ranges::stress_or_zero_pa());
  h.mean_stress.compressive =
      m.optional_enum("compressive", CompressiveMean::ignore, kCompressiveNames);
  check(m, validate(h.mean_stress, m.prefix()));
  if (const auto d = t.optional_table("del")) {
    DamageEquivalentParams p;
    p.slope = d->required_double("slope", ranges::sn_slope());
    p.reference_cycles = d->required_double("reference_cycles", ranges::sn_cycles());
    h.del = p;
  }
  return h;
}

PostPolar read_polar(const TomlTableReader& t, const PostConfig& cfg) {
  PostPolar p;
  p.channel = t.required_string("channel");
  p.where = where(t, "channel");
  p.name = t.optional_string("name", p.channel);
  check_output_name(t, t.has("name") ? "name" : "channel", p.name);
  check_unique(t, t.has("name") ? "name" : "channel", cfg.polars, p.name, "polar");
  p.statistic = t.optional_enum("statistic", PeakStatistic::peak, kStatisticNames);
  p.headings = read_headings(t);
  return p;
}

PostEnvelope read_envelope(const TomlTableReader& t, const PostConfig& cfg) {
  PostEnvelope e;
  e.name = t.required_string("name");
  check_output_name(t, "name", e.name);
  check_unique(t, "name", cfg.envelopes, e.name, "envelope");
  if (t.has("event") == t.has("channel")) t.fail("event", "give exactly one of event or channel");
  if (t.has("event")) {
    e.event = t.required_string("event");
    e.where = where(t, "event");
  } else {
    e.channel = t.required_string("channel");
    e.where = where(t, "channel");
    e.statistic = t.optional_enum("statistic", PeakStatistic::peak, kStatisticNames);
    e.allowable = t.required_double("allowable", ranges::channel_value());
  }
  e.headings = read_headings(t);
  e.speeds.min_kn = t.optional_double("speed_min_kn", 0.0, Rule::range(-100.0, 100.0));
  e.speeds.step_kn = t.optional_double("speed_step_kn", 5.0, Rule::range(0.01, 100.0));
  e.speeds.n = static_cast<int>(t.optional_int64("speed_count", 7, Rule::range(1, 1000)));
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
