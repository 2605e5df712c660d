// The post file's parameter descriptions (core/param.hpp): the keys of post.toml's tables, read
// by campaign/config/param_toml.hpp and listed in docs/config-reference.md.
//
// They live here and not beside their structs: postproc/ is a library of its own, independent
// of core (README "Layout"), so postproc's structs (BinSpec, SnModifiers, ...) are described by
// free functions in campaign, which depends on both. A table curve's file or arrays are read by
// hand in post_config.cpp, as before.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/post/post.hpp"
#include "core/name_table.hpp"
#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::campaign {

// Bounds that keep a post.toml's memory and output count finite and stated (README
// "Post-processing"): bins of at most kMaxBins (a matrix is limited in post_config.cpp),
// headings every 0.5 deg at the finest.
inline constexpr std::int64_t kMaxBins = 10000;
inline constexpr double kMinHeadingStepDeg = 0.5;

inline constexpr core::NameTable<postproc::ResidualMode, 6> kResidualNames{
    {{"half_cycles", postproc::ResidualMode::half_cycles},
     {"repeat", postproc::ResidualMode::repeat},
     {"discard", postproc::ResidualMode::discard},
     {"full_cycles", postproc::ResidualMode::full_cycles},
     {"clormann_seeger", postproc::ResidualMode::clormann_seeger},
     {"din45667", postproc::ResidualMode::din45667}}};
inline constexpr core::NameTable<postproc::CountingMethod, 3> kMethodNames{
    {{"astm", postproc::CountingMethod::astm},
     {"four_point", postproc::CountingMethod::four_point},
     {"hcm", postproc::CountingMethod::hcm}}};
inline constexpr core::NameTable<postproc::MeanStressRule, 7> kMeanStressRuleNames{
    {{"none", postproc::MeanStressRule::none},
     {"soderberg", postproc::MeanStressRule::soderberg},
     {"goodman", postproc::MeanStressRule::goodman},
     {"gerber", postproc::MeanStressRule::gerber},
     {"morrow", postproc::MeanStressRule::morrow},
     {"swt", postproc::MeanStressRule::swt},
     {"walker", postproc::MeanStressRule::walker}}};
inline constexpr core::NameTable<postproc::CompressiveMean, 2> kCompressiveNames{
    {{"ignore", postproc::CompressiveMean::ignore}, {"apply", postproc::CompressiveMean::apply}}};
inline constexpr core::NameTable<postproc::SnTail, 3> kSnTailNames{
    {{"extrapolate", postproc::SnTail::extrapolate},
     {"endurance_limit", postproc::SnTail::endurance_limit},
     {"cutoff", postproc::SnTail::cutoff}}};
inline constexpr core::NameTable<postproc::MinerRule, 2> kMinerNames{
    {{"original", postproc::MinerRule::original}, {"consistent", postproc::MinerRule::consistent}}};
inline constexpr core::NameTable<postproc::LifeReductionJoin, 2> kJoinNames{
    {{"fade", postproc::LifeReductionJoin::fade}, {"step", postproc::LifeReductionJoin::step}}};

// [post]: the campaign's exposure, overridden when given (an optional in PostConfig, hence this
// plain struct: the reader copies a value only when its key is present).
struct PostTableParams {
  postproc::ResidualMode residual = postproc::ResidualMode::half_cycles;
  postproc::CountingMethod method = postproc::CountingMethod::astm;
  double cycles_per_year = 0.0;
  double design_life_cycles = 0.0;
  int worst_cases = 10;
};

template <class V>
void describe(V& v, PostTableParams& p) {
  namespace rg = core::ranges;
  v.choice({"residual", "what rainflow does with the residual of each record"}, p.residual,
           kResidualNames);
  v.choice({"method",
            "rainflow counting: astm (E1049 5.4.4), four_point (DIN 45667), hcm (Clormann-Seeger, "
            "from the signal's zero)"},
           p.method, kMethodNames);
  v.number({"cycles_per_year", "embarked on-deck cycles a year", rg::cycles_per_year(), false,
            core::KeyUnit::si, "the campaign's cycles_per_year"},
           p.cycles_per_year);
  v.number({"design_life_cycles", "on-deck cycles over the design life", rg::design_life_cycles(),
            false, core::KeyUnit::si, "the campaign's design_life_cycles"},
           p.design_life_cycles);
  v.integer({"worst_cases", "cases listed by design-life damage in the worst-case table",
             core::Rule::range(0, 10000)},
            p.worst_cases);
}

// A [[spectrum]]'s range_bins, mean_bins and from_to_bins: n bins over [lo, hi] in the
// channel's unit. hi > lo is checked by the reader.
template <class V>
void describe(V& v, postproc::BinSpec& b) {
  namespace rg = core::ranges;
  v.number({"lo", "lower edge of the first bin, in the channel's unit", rg::channel_value(),
            core::kRequired},
           b.lo);
  v.number({"hi", "upper edge of the last bin, in the channel's unit (> lo)", rg::channel_value(),
            core::kRequired},
           b.hi);
  v.integer({"n", "number of bins", core::Rule::range(1, kMaxBins), core::kRequired}, b.n);
}

// A [[sn_curve]]'s tail beyond its last point (read for either form).
template <class V>
void describe(V& v, postproc::SnTailParams& t) {
  namespace rg = core::ranges;
  v.choice({"tail", "the curve beyond its last point"}, t.kind, kSnTailNames);
  v.number({"endurance_stress_pa", "tail = \"endurance_limit\": infinite life below this stress",
            rg::stress_or_zero_pa()},
           t.endurance_stress_pa);
  v.number({"cutoff_cycles", "tail = \"cutoff\": no damage beyond this many cycles",
            rg::sn_cycles_or_zero()},
           t.cutoff_cycles);
}

// A [[sn_curve]]'s name and form: a Basquin curve of segments, a table of points, or a curve
// of the library.
enum class SnForm { basquin, table, library };
inline constexpr core::NameTable<SnForm, 3> kSnFormNames{
    {{"basquin", SnForm::basquin}, {"table", SnForm::table}, {"library", SnForm::library}}};
struct SnCurveHeader {
  std::string name;
  SnForm form = SnForm::basquin;
};
template <class V>
void describe(V& v, SnCurveHeader& h) {
  v.text({"name", "what a hotspot's sn_curve calls it", {}, core::kRequired}, h.name);
  v.choice({"form",
            "the curve's form: Basquin segments, a table of points or a library curve",
            {},
            core::kRequired},
           h.form, kSnFormNames);
}

// form = "basquin": the slopes of its segments from the anchor point on, and the cycles of the
// knees between them (arrays of any length: v.number_list).
struct BasquinArrays {
  std::vector<double> slopes, knee_cycles;
};
template <class V>
void describe(V& v, BasquinArrays& a) {
  namespace rg = core::ranges;
  v.number_list({"slopes", "S-N slope m of each segment, from the anchor point on", rg::sn_slope(),
                 core::kRequired},
                a.slopes);
  v.number_list({"knee_cycles", "cycles at the knee after each segment but the last",
                 rg::sn_cycles(), false, core::KeyUnit::si, "none (one segment)"},
                a.knee_cycles);
}

// form = "basquin": the anchor point of the first segment.
template <class V>
void describe(V& v, postproc::BasquinParams& p) {
  namespace rg = core::ranges;
  v.number(
      {"stress_pa", "stress S_0 of a point of the first segment", rg::stress_pa(), core::kRequired},
      p.stress_pa);
  v.number({"cycles", "cycles N_0 at stress_pa", rg::sn_cycles(), core::kRequired}, p.cycles);
}

// form = "table": the curve's points, as the arrays or as a CSV file whose columns are named by
// the same keys and read under the same rules (campaign/config/param_csv.hpp): a value in the
// file is named at its line there. Points must be at least 2, stresses decreasing and cycles
// increasing (postproc validate(SnTableParams), named at the element).
struct SnTablePoints {
  std::string file;
  std::vector<double> stress_pa, cycles;
};
template <class V>
void describe(V& v, SnTablePoints& t) {
  namespace rg = core::ranges;
  v.file({"file",
          "a CSV file of the points, columns stress_pa and cycles (relative to this file), "
          "instead of the arrays",
          {},
          false,
          core::KeyUnit::si,
          "none: the arrays"},
         t.file);
  v.number_list({"stress_pa", "stress of each point, decreasing (or the file's column)",
                 rg::stress_pa(), false, core::KeyUnit::si, "the file's column"},
                t.stress_pa);
  v.number_list({"cycles", "cycles to failure at each point's stress (or the file's column)",
                 rg::sn_cycles(), false, core::KeyUnit::si, "the file's column"},
                t.cycles);
}

// form = "library": a standard curve by name (campaign/post/sn_library.hpp) and the detail's
// thickness for its thickness effect.
struct LibrarySnParams {
  std::string curve;
  double thickness_m = 0.0;
};

template <class V>
void describe(V& v, LibrarySnParams& p) {
  v.text({"curve",
          "a library curve: \"DNV-RP-C203:<curve>:air|seawater_cp|free_corrosion\" or "
          "\"EN1993-1-9:<category>[:shear]\" (configs/sn_curves.toml)",
          {},
          core::kRequired},
         p.curve);
  v.number({"thickness_m",
            "plate thickness t of the detail (DNV-RP-C203 2.4.3: stresses times (t/t_ref)^k "
            "above t_ref; 0 = at or below t_ref)",
            core::Rule::range(0.0, 1.0)},
           p.thickness_m);
}

// [sn_curve.modifiers]: strength factors (S-N stresses times their product) and the life
// reduction below life_reduction_below_cycles.
template <class V>
void describe(V& v, postproc::SnModifiers& m) {
  namespace rg = core::ranges;
  v.number({"surface", "surface finish factor", rg::fatigue_factor()}, m.surface);
  v.number({"size", "size factor", rg::fatigue_factor()}, m.size);
  v.number({"impact", "impact factor", rg::fatigue_factor()}, m.impact);
  v.number({"reliability", "reliability factor", rg::fatigue_factor()}, m.reliability);
  v.number({"temperature", "temperature factor", rg::fatigue_factor()}, m.temperature);
  v.number({"corrosion", "corrosion factor", rg::fatigue_factor()}, m.corrosion);
  v.number({"flaw", "initial-flaw (flaw tolerance) factor", rg::fatigue_factor()}, m.flaw);
  v.number({"life_reduction", "factor f >= 1 dividing the life at low cycle counts",
            rg::fatigue_factor()},
           m.life_reduction);
  v.number({"life_reduction_below_cycles", "life_reduction applies below this many cycles",
            rg::sn_cycles()},
           m.life_reduction_below_cycles);
  v.choice({"join", "how the life reduction ends at life_reduction_below_cycles"}, m.join,
           kJoinNames);
}

// A [[hotspot]]'s own keys: sigma = pa_per_unit * value + offset_pa. The name's characters, its
// uniqueness, pa_per_unit != 0 and the S-N curve's existence are checked by the reader.
template <class V>
void describe(V& v, PostHotspot& h) {
  namespace rg = core::ranges;
  v.text({"name",
          "names the hotspot's output files (letters, digits, '_', '-', '.')",
          {},
          core::kRequired},
         h.name);
  v.text({"channel", "the stored channel whose cycles load this hotspot", {}, core::kRequired},
         h.channel);
  v.number({"pa_per_unit", "stress per channel unit, Pa per the channel's unit (not 0)",
            rg::stress_factor()},
           h.pa_per_unit);
  v.number({"offset_pa", "stress at a channel value of 0", rg::stress_offset_pa()}, h.offset_pa);
  v.text({"sn_curve",
          "the name of a [[sn_curve]], or of a library curve (\"DNV-RP-C203:D:air\", "
          "\"EN1993-1-9:71\": configs/sn_curves.toml)",
          {},
          core::kRequired},
         h.sn_curve);
  v.choice({"miner",
            "original (no damage below the endurance limit) or consistent (Haibach: the limit "
            "falls with damage, over the campaign's whole spectrum)"},
           h.miner, kMinerNames);
  v.number({"miner_depression_exponent",
            "miner = \"consistent\": q of S_D(D) = S_D (1 - D)^(1/q); 0 = last S-N slope - 1",
            core::Rule::range(0.0, 100.0)},
           h.consistent.depression_exponent);
}

// [hotspot.mean_stress].
template <class V>
void describe(V& v, postproc::MeanStressCorrection& c) {
  namespace rg = core::ranges;
  v.choice({"rule", "mean-stress correction of each cycle", {}, core::kRequired}, c.rule,
           kMeanStressRuleNames);
  v.number({"yield_pa", "yield strength, needed by soderberg", rg::stress_or_zero_pa()},
           c.yield_pa);
  v.number(
      {"ultimate_pa", "ultimate strength, needed by goodman and gerber", rg::stress_or_zero_pa()},
      c.ultimate_pa);
  v.choice({"compressive", "whether a compressive mean is corrected too"}, c.compressive,
           kCompressiveNames);
  v.number({"true_fracture_pa", "true fracture strength sigma_f', needed by morrow",
            rg::stress_or_zero_pa()},
           c.true_fracture_pa);
  v.number({"walker_exponent", "Walker's exponent gamma, used by walker (0.5 = swt)",
            core::Rule::range_above(0.0, 1.0)},
           c.walker_exponent);
}

// [hotspot.del]: a damage-equivalent range of the channel over the design life.
template <class V>
void describe(V& v, postproc::DamageEquivalentParams& p) {
  namespace rg = core::ranges;
  v.number({"slope", "S-N slope m of the equivalence", rg::sn_slope(), core::kRequired}, p.slope);
  v.number({"reference_cycles", "cycles N_ref the equivalent range is stated at", rg::sn_cycles(),
            core::kRequired},
           p.reference_cycles);
}

// A [[spectrum]]'s channel (its bins: BinSpec).
struct SpectrumChannel {
  std::string channel;
};
template <class V>
void describe(V& v, SpectrumChannel& s) {
  v.text({"channel",
          "the stored channel whose rainflow cycles are binned (one [[spectrum]] each)",
          {},
          core::kRequired},
         s.channel);
}

// The per-case value a [[polar]] plots or an [[envelope]] judges.
inline constexpr core::NameTable<PeakStatistic, 3> kStatisticNames{
    {{"peak", PeakStatistic::peak}, {"max", PeakStatistic::max}, {"min", PeakStatistic::min}}};

// A [[polar]]'s channel, name and statistic (its grid: HeadingGrid). The name's characters and
// uniqueness are checked by the reader.
struct PolarKeys {
  std::string channel;
  std::optional<std::string> name;  // absent: the channel's
  PeakStatistic statistic = PeakStatistic::peak;
};
template <class V>
void describe(V& v, PolarKeys& p) {
  v.text({"channel",
          "the stored channel whose per-case statistic is plotted over heading",
          {},
          core::kRequired},
         p.channel);
  v.text({"name", "names the polar's output files", {}, false, core::KeyUnit::si, "the channel"},
         p.name);
  v.choice({"statistic", "the per-case value: peak (largest magnitude), max or min"}, p.statistic,
           kStatisticNames);
}

// An [[envelope]]'s name and what it judges: an event, or a channel's statistic against an
// allowable (exactly one of event and channel: the reader checks it).
struct EnvelopeTarget {
  std::string name;
  std::optional<std::string> event, channel;
};
template <class V>
void describe(V& v, EnvelopeTarget& e) {
  v.text({"name", "names the envelope's output files", {}, core::kRequired}, e.name);
  v.text({"event",
          "a case is outside the envelope when it has this event (first_slide, ...)",
          {},
          false,
          core::KeyUnit::si,
          "none (give channel)"},
         e.event);
  v.text({"channel",
          "or: a case is outside when the statistic of this channel exceeds allowable",
          {},
          false,
          core::KeyUnit::si,
          "none (give event)"},
         e.channel);
}
struct EnvelopeLimit {
  PeakStatistic statistic = PeakStatistic::peak;
  double allowable = 0.0;
};
template <class V>
void describe(V& v, EnvelopeLimit& l) {
  v.when(true, "channel is given", [&] {
    v.choice({"statistic", "the per-case value: peak (largest magnitude), max or min"}, l.statistic,
             kStatisticNames);
    v.number({"allowable", "the largest allowed statistic, in the channel's unit",
              core::ranges::channel_value(), core::kRequired},
             l.allowable);
  });
}

// The heading grid of a [[polar]] or an [[envelope]] (the step must divide 360: the reader).
// Degrees as written (no conversion): the grid is compared with headings in degrees.
template <class V>
void describe(V& v, postproc::HeadingGrid& g) {
  v.number({"heading_step_deg", "heading bin width (must divide 360)",
            core::Rule::range(kMinHeadingStepDeg, 180.0)},
           g.step_deg);
  v.flag({"mirror", "fold port and starboard headings together"}, g.mirror);
}

// The speed grid of an [[envelope]], in knots as written.
template <class V>
void describe(V& v, postproc::SpeedGrid& g) {
  v.number({"speed_min_kn", "first ship speed of the grid", core::Rule::range(-100.0, 100.0)},
           g.min_kn);
  v.number({"speed_step_kn", "ship speed step of the grid", core::Rule::range(0.01, 100.0)},
           g.step_kn);
  v.integer({"speed_count", "number of ship speeds", core::Rule::range(1, 1000)}, g.n);
}

inline constexpr core::NameTable<EnvelopeAxes, 2> kEnvelopeAxesNames{
    {{"heading_speed", EnvelopeAxes::heading_speed},
     {"wind_over_deck", EnvelopeAxes::wind_over_deck}}};

// An [[envelope]]'s grid: heading x ship speed (the keys of HeadingGrid and SpeedGrid above), or
// relative wind direction x relative wind speed over the deck (SHOL wind specifications). The
// wind grid's defaults: every 15 deg, 0-50 kn in 5 kn steps.
struct EnvelopeGridKeys {
  EnvelopeForm form;
  std::string group_by;
  std::string deck_limits;
  postproc::HeadingGrid wind_dirs;
  postproc::SpeedGrid wind_speeds{0.0, 5.0, 11};
};

template <class V>
void describe(V& v, EnvelopeGridKeys& k) {
  EnvelopeForm& f = k.form;
  v.choice({"axes",
            "the grid: the case's heading and ship speed, or the relative wind over the deck "
            "(direction from the bow, + from starboard, and speed) from its true wind and ship "
            "speed"},
           f.axes, kEnvelopeAxesNames);
  v.flag({"margin",
          "also chart the worst margin allowable - value per cell (a channel limit only), with "
          "the limit contour"},
         f.margin);
  v.flag({"mirror", "fold port and starboard headings (or wind directions) together"},
         f.headings.mirror);
  v.text({"group_by",
          "campaign axes (comma-separated; \"phase\" for the phase) whose levels, with the sea "
          "state, each get their own chart: one per sea state and aircraft configuration"},
         k.group_by);
  v.when(f.axes == EnvelopeAxes::heading_speed, "axes = \"heading_speed\"", [&] {
    v.number({"heading_step_deg", "heading bin width (must divide 360)",
              core::Rule::range(kMinHeadingStepDeg, 180.0)},
             f.headings.step_deg);
    describe(v, f.speeds);
  });
  v.when(f.axes == EnvelopeAxes::wind_over_deck, "axes = \"wind_over_deck\"", [&] {
    v.number({"wind_dir_step_deg", "relative wind direction bin width (must divide 360)",
              core::Rule::range(kMinHeadingStepDeg, 180.0)},
             k.wind_dirs.step_deg);
    v.number({"wind_speed_min_kn", "first relative wind speed of the grid",
              core::Rule::range(0.0, 200.0)},
             k.wind_speeds.min_kn);
    v.number({"wind_speed_step_kn", "relative wind speed step of the grid",
              core::Rule::range(0.01, 100.0)},
             k.wind_speeds.step_kn);
    v.integer({"wind_speed_count", "number of relative wind speeds", core::Rule::range(1, 1000)},
              k.wind_speeds.n);
    v.text({"deck_limits",
            "a deck_limits.csv of `dicamp quasistatic --limits` (relative to this file): the "
            "report states its static deck-motion limits beside the charts, with the sea "
            "states' ship roll and pitch peaks"},
           k.deck_limits);
  });
}

}  // namespace dicamp::campaign
