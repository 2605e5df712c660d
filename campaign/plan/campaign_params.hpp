// The campaign file's own keys described (core/param.hpp): [campaign], its [[campaign.limit]]
// and [[campaign.derived]] tables, the [[phase]] and [[axis]] tables with [[axis.levels]]; read
// by campaign/config/param_toml.hpp in plan_read.cpp and plan_axes.cpp and listed in
// docs/config-reference.md. Plain structs rather than CampaignPlan and the planner's Axis, whose
// defaults differ (the plan's seed starts at 0 where the file's default is 1). What a key holds
// that the planner interprets (the dotted keys of `set`, an axis's `values`, a `when` table) is
// described as v.nested (its shape): its content is the case, aircraft and ship parameters the
// key names, read through their own descriptions when each combination is read.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/name_table.hpp"
#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::campaign {

struct CampaignHeader {
  std::string name;
  std::uint64_t seed = 1;
  double cycles_per_year = 480.0;
  double design_life_cycles = 12000.0;
  std::string fatigue_channels;
  double fatigue_gate = 0.0;
  std::string timeseries_channels;
  double peak_window_s = 0.0;
  std::string peak_channels;
};

template <class V>
void describe(V& v, CampaignHeader& h) {
  namespace rg = core::ranges;
  v.name(
      {"name", "the campaign's name, the first part of each case's (name/id)", {}, core::kRequired},
      h.name);
  v.integer({"seed", "campaign seed; each case's seed derives from it and the case id",
             core::Rule::non_negative()},
            h.seed);
  v.number({"cycles_per_year", "embarked on-deck cycles a year", rg::cycles_per_year()},
           h.cycles_per_year);
  v.number({"design_life_cycles", "on-deck cycles over the design life", rg::design_life_cycles()},
           h.design_life_cycles);
  v.text({"fatigue_channels", "channels (globs) whose turning points are stored"},
         h.fatigue_channels);
  v.number({"fatigue_gate", "turning-point gate, in each fatigue channel's unit",
            rg::channel_magnitude()},
           h.fatigue_gate);
  v.text({"timeseries_channels", "channels (globs) whose time series are stored (\"\": none)"},
         h.timeseries_channels);
  v.number({"peak_window_s", "> 0: store only windows this long around the peaks of peak_channels",
            rg::duration_or_zero_s()},
           h.peak_window_s);
  v.text({"peak_channels", "channels whose peaks frame the stored windows"}, h.peak_channels);
}

// [[campaign.limit]]: exceedances of min or max recorded per case (at least one of them).
struct LimitKeys {
  std::string channels;
  std::optional<double> min, max;
};

template <class V>
void describe(V& v, LimitKeys& l) {
  namespace rg = core::ranges;
  v.text({"channels", "channels (globs) the limit applies to", {}, core::kRequired}, l.channels);
  v.number({"min", "lower limit, in each channel's unit", rg::channel_value(), false,
            core::KeyUnit::si, "none (min or max required)"},
           l.min);
  v.number({"max", "upper limit, in each channel's unit", rg::channel_value(), false,
            core::KeyUnit::si, "none (min or max required)"},
           l.max);
}

// [[campaign.derived]]: a channel offset + sum factor x channel formed inside each case run.
struct DerivedKeys {
  std::string name;
  std::string unit = "1";
  double offset = 0.0;
  double gate = 0.0;
  std::vector<std::pair<std::string, double>> terms;  // (channel, factor), file order
};

template <class V>
void describe(V& v, DerivedKeys& d) {
  namespace rg = core::ranges;
  v.text({"name",
          "the channel's name (/turning_points/<name>; no '/', ' ', ',', '*' or '?')",
          {},
          core::kRequired},
         d.name);
  v.text({"unit", "the derived channel's unit (stored with it)"}, d.unit);
  v.number({"offset", "constant c of c + sum factor x channel, in the derived unit",
            rg::channel_value()},
           d.offset);
  v.number({"gate", "turning-point gate, in the derived unit", rg::channel_magnitude()}, d.gate);
  v.number_table({"terms",
                  "factor of each channel, { \"probe.radial\" = a, ... }: derived unit per "
                  "channel unit",
                  rg::channel_value(), core::kRequired},
                 d.terms);
}

// [[phase]]: an operating phase, its time per on-deck cycle and what it sets.
struct PhaseKeys {
  std::string name;
  double time_s = 0.0;
  bool has_set = false, has_scale = false;
};

// The `set` and `scale` tables of a phase or a level: values by the dotted key of the case
// template ("motion.speed_kn"), the aircraft file ("aircraft_file.aircraft.mass_kg") or the
// ship file ("ship_file.hull.gm_m"), checked by those keys' own rules.
template <class V>
void describe_settings(V& v, bool& has_set, bool& has_scale) {
  v.nested({"set", "values this sets, by dotted key of the case, aircraft_file or ship_file"},
           has_set, "a table of dotted keys = values");
  v.nested({"scale", "factors this multiplies the template's values by, by dotted key"}, has_scale,
           "a table of dotted keys = factors");
}

template <class V>
void describe(V& v, PhaseKeys& p) {
  v.text({"name", "the phase's name (a condition's when.phase names it)", {}, core::kRequired},
         p.name);
  v.number({"time_s", "time of the phase per on-deck cycle (its weight share)",
            core::ranges::phase_time_s(), core::kRequired},
           p.time_s);
  describe_settings(v, p.has_set, p.has_scale);
}

// [[axis]]: a factor, its levels given as `values` (with `p` or `fold`) or as [[axis.levels]].
enum class AxisFold { none, port_starboard };
inline constexpr core::NameTable<AxisFold, 2> kAxisFoldNames{
    {{"none", AxisFold::none}, {"port_starboard", AxisFold::port_starboard}}};

struct AxisKeys {
  std::string name;
  std::string key;
  bool has_values = false;
  std::vector<double> p;
  AxisFold fold = AxisFold::none;
  bool has_when = false;
};

template <class V>
void describe(V& v, AxisKeys& a) {
  v.text({"name",
          "the axis's name (not \"phase\"; levels are reported under it)",
          {},
          core::kRequired},
         a.name);
  v.text({"key", "the dotted key its values (or levels' value) set: \"motion.heading_deg\""},
         a.key);
  v.nested({"values", "one level per value, each setting key (with p or fold)"}, a.has_values,
           "an array of values of key");
  v.number_list({"p", "probability of each value (with values; they sum to 1 within 1e-9)",
                 core::Rule::range(0.0, 1.0), false, core::KeyUnit::si, "none"},
                a.p);
  v.choice({"fold",
            "port_starboard: values 0, s, 2s ... 180 at equal time over 360 deg, mirror "
            "headings folded (p 1/N at 0 and 180, 2/N between, N = 360/s)"},
           a.fold, kAxisFoldNames);
  v.nested({"when",
            "the axis applies only where these hold: { phase = [\"launch_1\"], sea_state = "
            "\"5\" }"},
           a.has_when, "a table of phase or earlier axis = level or [levels]");
}

// [[axis.levels]]: a level given as a table (instead of an axis's values).
struct LevelKeys {
  std::string name;
  double p = 0.0;
  bool has_value = false, has_set = false, has_scale = false;
};

template <class V>
void describe(V& v, LevelKeys& l) {
  v.text({"name", "the level's name (a when condition names it)", {}, core::kRequired}, l.name);
  v.number({"p", "the level's probability (an axis's levels sum to 1 within 1e-9)",
            core::Rule::range(0.0, 1.0), core::kRequired},
           l.p);
  v.nested({"value", "the value of the axis's key at this level"}, l.has_value,
           "a value of the axis key");
  describe_settings(v, l.has_set, l.has_scale);
}

}  // namespace dicamp::campaign
