#include "campaign/config/param_reference.hpp"

#include <array>
#include <cstdlib>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "campaign/config/case_config.hpp"
#include "campaign/config/case_motion_params.hpp"
#include "campaign/config/case_overrides.hpp"
#include "campaign/config/rao_formats.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/plan/campaign_params.hpp"
#include "campaign/plan/record_length.hpp"
#include "campaign/post/post_params.hpp"
#include "core/aircraft.hpp"
#include "core/deck_limits.hpp"
#include "core/name_table.hpp"
#include "core/number_text.hpp"
#include "core/oleo.hpp"
#include "core/quasistatic.hpp"
#include "core/rao.hpp"
#include "core/sea_state.hpp"
#include "core/seaway.hpp"
#include "core/simulation.hpp"
#include "core/spectrum.hpp"
#include "core/tire.hpp"
#include "core/validation.hpp"

namespace dicamp::campaign {
namespace {

// The visitor that turns a description into rows; defaults come from a default-constructed
// struct (the initialisers are the defaults), conditions are entered whatever their value.
class RowCollector {
 public:
  RowCollector(std::vector<ParamRow>& rows, ParamRow table)
      : rows_(rows), table_(std::move(table)) {}

  void number(const core::Param& p, double& x) {
    add(p, ParamKind::number, default_number(p.unit, x), "");
  }
  void numbers(const core::Param& p, std::span<double> x) {
    std::string d = "[";
    for (std::size_t i = 0; i < x.size(); ++i) d += (i ? ", " : "") + default_number(p.unit, x[i]);
    add(p, ParamKind::numbers, d + "]", "");
    rows_.back().count = static_cast<int>(x.size());
  }
  void number_list(const core::Param& p, std::vector<double>& x) {
    std::string d = "[";
    for (std::size_t i = 0; i < x.size(); ++i) d += (i ? ", " : "") + default_number(p.unit, x[i]);
    add(p, ParamKind::number_list, d + "]", "");
  }
  void name(const core::Param& p, std::string& x) { add(p, ParamKind::name, quoted(x), ""); }
  void text(const core::Param& p, std::string& x) { add(p, ParamKind::text, quoted(x), ""); }
  // Optional keys with no default (case_motion_params.hpp): the default is Param::default_doc.
  void number(const core::Param& p, std::optional<double>&) { add(p, ParamKind::number, "", ""); }
  template <std::size_t N>
  void numbers(const core::Param& p, std::optional<std::array<double, N>>&) {
    add(p, ParamKind::numbers, "", "");
    rows_.back().count = static_cast<int>(N);
  }
  void text(const core::Param& p, std::optional<std::string>&) { add(p, ParamKind::text, "", ""); }
  void texts(const core::Param& p, std::optional<std::vector<std::string>>&) {
    add(p, ParamKind::texts, "", "");
  }
  void file(const core::Param& p, std::string& x) { add(p, ParamKind::text, quoted(x), ""); }
  void number_table(const core::Param& p, std::vector<std::pair<std::string, double>>&) {
    add(p, ParamKind::number_table, "{}", "");
  }
  void nested(const core::Param& p, bool&, std::string_view shape) {
    add(p, ParamKind::nested, "none", "");
    rows_.back().shape = std::string(shape);
  }
  template <class Int>
  void integer(const core::Param& p, Int& x) {
    add(p, ParamKind::integer, std::to_string(x), "");
  }
  void flag(const core::Param& p, bool& x) { add(p, ParamKind::flag, x ? "true" : "false", ""); }
  template <class E, std::size_t K>
  void choice(const core::Param& p, E& x, const core::NameTable<E, K>& names) {
    add(p, ParamKind::choice, quoted(core::name_of(names, x)), core::joined_names(names));
  }
  template <class F>
  void when(bool, std::string_view condition, F&& more) {
    const std::string outer = condition_;
    condition_ = std::string(condition);
    more();
    condition_ = outer;
  }

 private:
  static std::string quoted(std::string_view s) {
    std::string q(1, '"');  // (built stepwise: GCC 12 warns falsely on "\"" + s + "\"")
    q.append(s).push_back('"');
    return q;
  }
  // A default as written: a value converted from SI back to degrees or knots is printed to 12
  // digits, so that 10 deg reads "10" and not the 10.000000000000002 of the round trip.
  static std::string default_number(core::KeyUnit unit, double si) {
    const double v = core::from_si(unit, si);
    if (unit == core::KeyUnit::si) return core::number_text(v);
    return core::number_text(std::strtod(core::significant_text(v, 12).c_str(), nullptr));
  }
  void add(const core::Param& p, ParamKind kind, std::string default_text, std::string choices) {
    ParamRow r = table_;
    r.key = std::string(p.key);
    r.kind = kind;
    r.unit = unit_of_key(r.key);
    r.required = p.required;
    r.default_from_context = !p.required && !p.default_doc.empty();
    r.default_text = p.required               ? ""
                     : r.default_from_context ? std::string(p.default_doc)
                                              : std::move(default_text);
    r.rule = p.rule;
    r.choices = std::move(choices);
    r.condition = condition_;
    r.doc = std::string(p.doc);
    r.override_key = table_.override_key + r.key;
    rows_.push_back(std::move(r));
  }

  std::vector<ParamRow>& rows_;
  ParamRow table_;  // file, table, where, override prefix, cli command
  std::string condition_;
};

template <class S, class Describe>
void collect(std::vector<ParamRow>& rows, ParamRow table, Describe describe_fn) {
  S s{};
  RowCollector c(rows, std::move(table));
  describe_fn(c, s);
}

ParamRow table(std::string file, std::string name, std::string where, std::string override_prefix,
               std::string cli = "") {
  ParamRow r;
  r.file = std::move(file);
  r.table = std::move(name);
  r.where = std::move(where);
  r.override_key = std::move(override_prefix);
  r.cli_command = std::move(cli);
  return r;
}

// The ship file (campaign/config/ship_config.hpp, core/rao.hpp).
void add_ship_file_rows(std::vector<ParamRow>& rows) {
  const auto any = [](auto& v, auto& s) { describe(v, s); };
  collect<ShipHeader>(rows, table("ship", "[ship]", "", "ship_file.ship."), any);
  collect<core::HullParams>(rows, table("ship", "[hull]", "", "ship_file.hull."), any);
  const ParamRow measured = table("ship", "[hull]", "a measured RAO table", "ship_file.hull.");
  collect<HullRaoFile>(rows, measured, any);
  collect<RaoFileOptions>(rows, measured, any);
  collect<DeckSpot>(rows, table("ship", "[deck]", "optional", "ship_file.deck."), any);
  collect<DeckPositions>(
      rows, table("ship", "[deck.positions]", "optional", "ship_file.deck.positions."), any);
  collect<DeckPoint>(
      rows, table("ship", "[[deck.point]]", "any number", "ship_file.deck.point[0]."), any);
  collect<DeckObject>(
      rows, table("ship", "[[deck.object]]", "any number", "ship_file.deck.object[0]."), any);
}

// The post file (campaign/post/post_params.hpp). A campaign cannot override its keys:
// override_key only names the key ("post.hotspot[0].pa_per_unit").
void add_post_file_rows(std::vector<ParamRow>& rows) {
  const auto any = [](auto& v, auto& s) { describe(v, s); };
  collect<PostTableParams>(rows, table("post", "[post]", "optional", "post.post."), any);
  collect<SpectrumChannel>(rows, table("post", "[[spectrum]]", "", "post.spectrum[0]."), any);
  collect<postproc::BinSpec>(
      rows,
      table("post", "[spectrum.range_bins]", "also mean_bins; from_to_bins optional",
            "post.spectrum[0].range_bins."),
      any);
  collect<SnCurveHeader>(rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."), any);
  collect<postproc::SnTailParams>(rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."),
                                  any);
  const auto basquin = [](auto& v, auto& s) {
    v.when(true, "form = \"basquin\"", [&] { describe(v, s); });
  };
  collect<postproc::BasquinParams>(rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."),
                                   basquin);
  collect<BasquinArrays>(rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."), basquin);
  collect<SnTablePoints>(
      rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."),
      [](auto& v, auto& s) { v.when(true, "form = \"table\"", [&] { describe(v, s); }); });
  collect<LibrarySnParams>(
      rows, table("post", "[[sn_curve]]", "", "post.sn_curve[0]."),
      [](auto& v, auto& s) { v.when(true, "form = \"library\"", [&] { describe(v, s); }); });
  collect<postproc::SnModifiers>(
      rows, table("post", "[sn_curve.modifiers]", "optional", "post.sn_curve[0].modifiers."), any);
  collect<PostHotspot>(rows, table("post", "[[hotspot]]", "", "post.hotspot[0]."), any);
  collect<postproc::MeanStressCorrection>(
      rows, table("post", "[hotspot.mean_stress]", "", "post.hotspot[0].mean_stress."), any);
  collect<postproc::DamageEquivalentParams>(
      rows, table("post", "[hotspot.del]", "optional", "post.hotspot[0].del."), any);
  collect<PolarKeys>(rows, table("post", "[[polar]]", "", "post.polar[0]."), any);
  collect<postproc::HeadingGrid>(rows, table("post", "[[polar]]", "", "post.polar[0]."), any);
  collect<EnvelopeTarget>(rows, table("post", "[[envelope]]", "", "post.envelope[0]."), any);
  collect<EnvelopeLimit>(rows, table("post", "[[envelope]]", "", "post.envelope[0]."), any);
  collect<EnvelopeGridKeys>(rows, table("post", "[[envelope]]", "", "post.envelope[0]."), any);
}

// The campaign file's own tables (campaign/plan/campaign_params.hpp, record_length.hpp): not
// overridable either.
void add_campaign_file_rows(std::vector<ParamRow>& rows) {
  const auto any = [](auto& v, auto& s) { describe(v, s); };
  collect<CampaignHeader>(rows, table("campaign", "[campaign]", "", "campaign.campaign."), any);
  collect<RecordLength>(
      rows,
      table("campaign", "[campaign.record_length]", "optional", "campaign.campaign.record_length."),
      any);
  collect<LimitKeys>(
      rows, table("campaign", "[[campaign.limit]]", "any number", "campaign.campaign.limit[0]."),
      any);
  collect<DerivedKeys>(
      rows,
      table("campaign", "[[campaign.derived]]", "any number", "campaign.campaign.derived[0]."),
      any);
  collect<PhaseKeys>(
      rows,
      table("campaign", "[[phase]]", "any number; none: one phase \"all\"", "campaign.phase[0]."),
      any);
  collect<AxisKeys>(rows, table("campaign", "[[axis]]", "any number", "campaign.axis[0]."), any);
  collect<LevelKeys>(
      rows,
      table("campaign", "[[axis.levels]]", "an axis's levels as tables, instead of values",
            "campaign.axis[0].levels[0]."),
      any);
}

// The case file's [motion] (campaign/config/case_motion_params.hpp, core/spectrum.hpp,
// core/seaway.hpp): its own keys, then those of each kind.
void add_motion_rows(std::vector<ParamRow>& rows) {
  const auto any = [](auto& v, auto& s) { describe(v, s); };
  collect<MotionKeys>(rows, table("case", "[motion]", "", "motion."), any);
  collect<FixedPose>(rows, table("case", "[motion]", "kind = \"fixed\"", "motion."), any);
  collect<MeasuredMotionFile>(rows, table("case", "[motion]", "kind = \"measured\"", "motion."),
                              any);
  collect<SeaStateName>(rows, table("case", "[motion]", "kind = \"seaway\"", "motion."), any);
  collect<core::SpectrumParams>(
      rows, table("case", "[motion]", "kind = \"seaway\"", "motion.", "seaway"), any);
  collect<SeaPeriods>(rows, table("case", "[motion]", "kind = \"seaway\"", "motion."), any);
  collect<core::SeawayParams>(
      rows, table("case", "[motion]", "kind = \"seaway\"", "motion.", "seaway"), any);
  // kind = "sinusoidal": one optional table per DOF (core::kDofNames), heave and roll standing
  // for the translations and the rotations.
  collect<core::Sinusoid>(
      rows,
      table("case", "[motion.heave]", "kind = \"sinusoidal\"; also surge, sway", "motion.heave."),
      [](auto& v, auto& s) { core::describe_sinusoid(v, s, false); });
  collect<core::Sinusoid>(
      rows,
      table("case", "[motion.roll]", "kind = \"sinusoidal\"; also pitch, yaw", "motion.roll."),
      [](auto& v, auto& s) { core::describe_sinusoid(v, s, true); });
}

}  // namespace

std::vector<ParamRow> described_parameters() {
  std::vector<ParamRow> rows;
  const auto any = [](auto& v, auto& s) { describe(v, s); };
  // The aircraft file: every [[station]]'s strut and tire (station[0] in the generated tests).
  collect<core::AircraftModel>(rows, table("aircraft", "[aircraft]", "", "aircraft_file.aircraft."),
                               any);
  collect<core::InertiaParams>(
      rows, table("aircraft", "[aircraft.inertia]", "", "aircraft_file.aircraft.inertia."), any);
  collect<core::StationParams>(
      rows, table("aircraft", "[[station]]", "1 to 3", "aircraft_file.station[0]."), any);
  collect<core::OleoParams>(
      rows, table("aircraft", "[station.oleo]", "", "aircraft_file.station[0].oleo."), any);
  collect<core::OleoStiffnessStage>(rows,
                                    table("aircraft", "[[station.oleo.stiffness_stage]]", "0 to 4",
                                          "aircraft_file.station[0].oleo.stiffness_stage[0]."),
                                    any);
  collect<core::OleoDampingStage>(
      rows,
      table("aircraft", "[[station.oleo.compression_damping]]", "0 to 4; also extension_damping",
            "aircraft_file.station[0].oleo.compression_damping[0]."),
      any);
  collect<core::OleoReliefValve>(
      rows,
      table("aircraft", "[station.oleo.compression_relief]", "optional; also extension_relief",
            "aircraft_file.station[0].oleo.compression_relief."),
      any);
  collect<core::TireParams>(
      rows, table("aircraft", "[station.tire]", "", "aircraft_file.station[0].tire."), any);
  collect<core::TireStage>(
      rows,
      table("aircraft", "[[station.tire.stiffness_stage]]", "1 to 4, the first at 0",
            "aircraft_file.station[0].tire.stiffness_stage[0]."),
      any);
  collect<core::ProbeParams>(
      rows, table("aircraft", "[probe]", "optional: fits a probe", "aircraft_file.probe."), any);
  collect<core::AeroParams>(
      rows, table("aircraft", "[aero]", "optional: no wind load without", "aircraft_file.aero."),
      any);
  collect<core::RotorParams>(
      rows, table("aircraft", "[rotor]", "optional: fits a rotor", "aircraft_file.rotor."), any);
  collect<core::AircraftLimits>(
      rows, table("aircraft", "[limits]", "optional", "aircraft_file.limits."), any);
  collect<core::NamedPoint>(
      rows, table("aircraft", "[[point]]", "any number", "aircraft_file.point[0]."), any);
  add_ship_file_rows(rows);
  // The case file (and a campaign's [template.*] tables).
  add_motion_rows(rows);
  collect<CaseSpec>(rows, table("case", "[case]", "", "case."),
                    [](auto& v, auto& s) { describe_case_table(v, s); });
  collect<core::SimulationOptions>(rows, table("case", "[operation]", "", "operation."),
                                   [](auto& v, auto& s) { describe_operation(v, s); });
  collect<OperationAircraft>(rows, table("case", "[operation]", "", "operation."), any);
  collect<OperationDeck>(rows, table("case", "[operation]", "", "operation."), any);
  collect<WindSettings>(rows, table("case", "[wind]", "optional", "wind."), any);
  collect<SecuringSettings>(rows, table("case", "[securing]", "optional", "securing."), any);
  collect<core::LashingParams>(
      rows, table("case", "[[securing.lashing]]", "0 to 8", "securing.lashing[0]."), any);
  collect<LashingEnds>(
      rows, table("case", "[[securing.lashing]]", "0 to 8", "securing.lashing[0]."), any);
  collect<ClearanceSpec>(rows, table("case", "[[clearance]]", "any number", "clearance[0]."), any);
  collect<CaseSpec>(rows, table("case", "[output]", "optional", "output."),
                    [](auto& v, auto& s) { describe_output(v, s); });
  collect<core::SimulationOptions>(rows, table("case", "[solver]", "", "solver."),
                                   [](auto& v, auto& s) { core::describe_solver(v, s); });
  collect<SolverFreeze>(rows, table("case", "[solver]", "", "solver."), any);
  add_post_file_rows(rows);
  add_campaign_file_rows(rows);
  // `dicamp seaway --sea-state-table FILE` (core/sea_state.hpp): read from that file only.
  collect<core::SeaState>(
      rows,
      table("sea-state table", "[[sea_state]]",
            "any number: `dicamp seaway --sea-state-table FILE`", "sea_state_table.sea_state[0]."),
      any);
  return rows;
}

std::vector<ParamRow> described_flags() {
  std::vector<ParamRow> rows;
  const auto flags = [](std::string command) {
    return table("command line", "dicamp " + command, "", "", command);
  };
  collect<SimulateOverrides>(rows, flags("simulate"),
                             [](auto& v, auto& s) { describe_simulate_overrides(v, s); });
  collect<double>(rows, flags("quasistatic"),
                  [](auto& v, auto& d) { describe_duration_override(v, d); });
  collect<core::QuasiStaticWindInputs>(rows, flags("quasistatic"),
                                       [](auto& v, auto& s) { describe(v, s); });
  collect<core::DeckLimitInputs>(rows, flags("quasistatic"),
                                 [](auto& v, auto& s) { describe(v, s); });
  return rows;
}

std::string unit_of_key(const std::string& key) {
  // Keys whose last word is a name, not a unit (the cos-2s exponent is "s").
  if (key == "spreading_s") return "";
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 22> suffixes{
      {{"_nms2", "N m s^2"}, {"_n_s_m", "N s/m"},  {"_n_m2", "N/m^2"},  {"_n_m3", "N/m^3"},
       {"_n_m", "N/m"},      {"_kg_m2", "kg m^2"}, {"_rad_s", "rad/s"}, {"_m_s", "m/s"},
       {"_s_m", "s/m"},      {"_m2", "m^2"},       {"_m3", "m^3"},      {"_pa", "Pa"},
       {"_kg", "kg"},        {"_deg", "deg"},      {"_kn", "kn"},       {"_hz", "Hz"},
       {"_rad", "rad"},      {"_n", "N"},          {"_m", "m"},         {"_s", "s"},
       {"_t", "t"},          {"_j", "J"}}};
  for (const auto& [suffix, unit] : suffixes)
    if (key.size() > suffix.size() && key.ends_with(suffix)) return std::string(unit);
  return "";
}

std::string option_of_key(std::string_view key) {
  std::string f(key);
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

std::string flag_of_key(const std::string& key) {
  std::string f;
  f.reserve(key.size() + 2);
  f.append("--").append(option_of_key(key));
  return f;
}

namespace {

// One row of a reference table: the key (or flag) cell, then unit, default, rule, description.
std::string markdown_row(const ParamRow& r, const std::string& first_cell, bool with_flag) {
  std::string rule = r.kind == ParamKind::choice ? "one of " + r.choices : r.rule.describe();
  if (r.kind == ParamKind::numbers)
    rule = std::to_string(r.count) + " numbers" +
           (rule.empty() ? "" : ", each " + rule.substr(std::string_view("must be ").size()));
  if (r.kind == ParamKind::number_list)
    rule = "numbers" +
           (rule.empty() ? "" : ", each " + rule.substr(std::string_view("must be ").size()));
  if (r.kind == ParamKind::name) rule = "a name";
  if (r.kind == ParamKind::texts) rule = "a list of strings";
  if (r.kind == ParamKind::number_table)
    rule = "a table of numbers" +
           (rule.empty() ? "" : ", each " + rule.substr(std::string_view("must be ").size()));
  if (r.kind == ParamKind::nested) rule = r.shape;
  std::string doc;
  for (const char c : r.doc) doc += c == '|' ? std::string("\\|") : std::string(1, c);
  if (!r.condition.empty()) doc += " (when " + r.condition + ")";
  if (with_flag && !r.cli_command.empty())
    doc += "; `dicamp " + r.cli_command + " " + flag_of_key(r.key) + "`";
  return "| `" + first_cell + "` | " + (r.unit.empty() ? "-" : r.unit) + " | " +
         (r.required ? "required" : r.default_text) + " | " + rule + " | " + doc + " |\n";
}

// The flags of the commands that run a case file, one table per command.
std::string flags_markdown() {
  std::string md =
      "\n## Command-line flags over a case file\n\n"
      "The flags of `dicamp simulate` and `dicamp quasistatic` that replace a value the case "
      "(or its aircraft) file gives, with the file's rules (exit 2, `--flag value: rule`).\n";
  std::string current;
  for (const ParamRow& r : described_flags()) {
    if (r.table != current) {
      current = r.table;
      md += "\n### `" + r.table +
            "`\n\n| flag | unit | default | rule | description |\n"
            "| --- | --- | --- | --- | --- |\n";
    }
    md += markdown_row(r, flag_of_key(r.key), false);
  }
  return md;
}

}  // namespace

std::string config_reference_markdown() {
  std::string md =
      "# Configuration reference\n\n"
      "Generated from the parameter descriptions in core (core/param.hpp) by "
      "`dicamp config-reference`; a test keeps this file current (regenerate with "
      "`build/release/dicamp config-reference > docs/config-reference.md`).\n\n"
      "Units are those of the key as written (SI inside). A rule is checked where the key is "
      "read: in a file (exit 2, `file:line: key = value: rule`), a campaign override (at the "
      "override's line) and a CLI flag.\n";
  std::string current;
  for (const ParamRow& r : described_parameters()) {
    const std::string heading =
        r.file + " file, `" + r.table + "`" + (r.where.empty() ? "" : " (" + r.where + ")");
    if (heading != current) {
      current = heading;
      md += "\n## " + heading +
            "\n\n| key | unit | default | rule | description |\n| --- | --- | --- | --- | --- |\n";
    }
    md += markdown_row(r, r.key, true);
  }
  return md + flags_markdown();
}

}  // namespace dicamp::campaign
