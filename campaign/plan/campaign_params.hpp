// The campaign file's [campaign] scalar keys described (core/param.hpp): read by
// campaign/config/param_toml.hpp in plan_read.cpp and listed in docs/config-reference.md. A
// plain struct rather than CampaignPlan itself, whose seed starts at 0 where the file's default
// is 1; its [[campaign.limit]] and [[campaign.derived]] tables are read by hand (plan_read.cpp).
#pragma once

#include <cstdint>
#include <string>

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

}  // namespace dicamp::campaign
