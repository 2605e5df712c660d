// Synthetic campaign output folders for the post-processing tests: case files written directly
// in the layout of campaign/run/result_writer.cpp (README "HDF5 layout"), no simulation.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"

namespace dicamp::test {

struct SyntheticCase {
  std::string id;
  double weight = 1.0;
  std::string sea_state = "5";
  double heading_deg = 0.0, speed_kn = 0.0;
  // The true wind /case records (speed, from relative to the bow); absent when not given.
  std::optional<double> true_wind_kn, true_wind_from_deg;
  // Peaks of /summary ship.roll_deg and ship.pitch_deg; the channels are absent when not given.
  std::optional<double> ship_roll_peak_deg, ship_pitch_peak_deg;
  // /summary/std of the ship channels (written with the peaks; NaN: none, as before).
  double ship_roll_std_deg = std::nan(""), ship_pitch_std_deg = std::nan("");
  std::vector<std::pair<std::string, std::string>> more_levels;  // after sea_state
  double record_s = 100.0;                                       // t_end - from_t_s
  std::vector<double> turning_points;  // stored as /turning_points/load [N]
  double peak_load = 0.0;              // /summary peak and max of "load"
  double slide = 0.0;                  // /summary peak of aircraft.slide_distance
  std::vector<std::string> events;
  // /timeseries: time_s and these channels (unit "N" for a name with "load", else "m"); none when
  // series_t is empty. peak_window_s > 0: written as the group's peak_window_s.
  std::vector<double> series_t;
  std::vector<std::pair<std::string, std::vector<double>>> series;
  double peak_window_s = 0.0;
  // /limits on aircraft.slide_distance with this max (NaN: a campaign without limits).
  double slide_limit_m = std::nan("");
  // /run's dicamp_version and model_revision (none when the version is empty).
  std::string dicamp_version;
  std::int64_t model_revision = 0;
};

// The optional groups of a synthetic case: time series, limits, run facts.
inline void write_synthetic_extras(campaign::H5Writer& h5, const SyntheticCase& c) {
  if (!c.series_t.empty()) {
    h5.create_group("/timeseries");
    if (c.peak_window_s > 0) h5.set_attr("/timeseries", "peak_window_s", c.peak_window_s);
    h5.write("/timeseries/time_s", c.series_t);
    for (const auto& [name, v] : c.series) {
      h5.write("/timeseries/" + name, v);
      const bool load = name.find("load") != std::string::npos;
      h5.set_attr("/timeseries/" + name, "unit", load ? "N" : "m");
    }
  }
  if (!std::isnan(c.slide_limit_m)) {
    h5.create_group("/limits");
    h5.set_attr("/limits", "count", std::size_t{1});
    h5.write_strings("/limits/channel", {"aircraft.slide_distance"});
    h5.write("/limits/min", std::vector<double>{-1000.0});
    h5.write("/limits/max", std::vector<double>{c.slide_limit_m});
    h5.write("/limits/value_min", std::vector<double>{0.0});
    h5.write("/limits/value_max", std::vector<double>{c.slide});
    h5.write("/limits/exceeded",
             std::span<const std::int64_t>(std::vector<std::int64_t>{c.slide > c.slide_limit_m}));
  }
  if (!c.dicamp_version.empty()) {
    h5.create_group("/run");
    h5.set_attr("/run", "dicamp_version", c.dicamp_version);
    h5.set_attr("/run", "model_revision", c.model_revision);
  }
}

// Campaign facts as write_result stores them: 480 embarked cycles a year, 12,000 over the
// design life, 600 s of on-deck time per cycle.
inline void write_synthetic_case(const std::string& dir, const SyntheticCase& c) {
  std::filesystem::create_directories(dir + "/cases");
  campaign::H5Writer h5(dir + "/cases/" + c.id + ".h5");
  h5.set_attr("/", "format", "dicamp case result 1");
  h5.set_attr("/", "case_id", c.id);
  h5.set_attr("/", "campaign", "synthetic");
  h5.set_attr("/", "weight", c.weight);
  h5.set_attr("/", "cycles_per_year", c.weight * 480.0);
  h5.set_attr("/", "cycles_design_life", c.weight * 12000.0);
  h5.set_attr("/", "exposure_s_per_cycle", c.weight * 600.0);
  h5.set_attr("/", "phases", "all");
  h5.set_attr("/", "levels", "sea_state=" + c.sea_state);
  char toml[256];
  std::snprintf(
      toml, sizeof toml,
      "[motion]\nkind = \"seaway\"\nsea_state = \"%s\"\nheading_deg = %.17g\nspeed_kn = %.17g\n",
      c.sea_state.c_str(), c.heading_deg, c.speed_kn);
  h5.write_strings("/inputs/case_toml", {toml});
  campaign::result_schema::ResultCase rc;  // what post reads of the case
  rc.id = c.id;
  rc.weight = c.weight;
  rc.exposure_s_per_cycle = c.weight * 600.0;
  rc.phases = "all";
  rc.levels = {{"sea_state", c.sea_state}};
  rc.levels.insert(rc.levels.end(), c.more_levels.begin(), c.more_levels.end());
  rc.sea_state = c.sea_state;
  rc.heading_deg = c.heading_deg;
  rc.speed_kn = c.speed_kn;
  rc.true_wind_speed_kn = c.true_wind_kn;
  rc.true_wind_from_deg = c.true_wind_from_deg;
  campaign::result_schema::write_result_case(h5, rc);
  std::vector<std::string> channels{"load", "aircraft.slide_distance"}, units{"N", "m"};
  std::vector<double> mn{-c.peak_load, 0.0}, mx{c.peak_load, c.slide}, pk{c.peak_load, c.slide};
  if (c.ship_roll_peak_deg && c.ship_pitch_peak_deg) {
    channels.insert(channels.end(), {"ship.roll_deg", "ship.pitch_deg"});
    units.insert(units.end(), {"deg", "deg"});
    mn.insert(mn.end(), {-*c.ship_roll_peak_deg, -*c.ship_pitch_peak_deg});
    mx.insert(mx.end(), {*c.ship_roll_peak_deg, *c.ship_pitch_peak_deg});
    pk.insert(pk.end(), {*c.ship_roll_peak_deg, *c.ship_pitch_peak_deg});
  }
  if (!std::isnan(c.ship_roll_std_deg)) {
    std::vector<double> sd(channels.size(), 0.0);
    sd[sd.size() - 2] = c.ship_roll_std_deg;
    sd.back() = c.ship_pitch_std_deg;
    h5.write("/summary/std", sd);
  }
  h5.write_strings("/summary/channel", channels);
  h5.write_strings("/summary/unit", units);
  h5.write("/summary/min", mn);
  h5.write("/summary/max", mx);
  h5.write("/summary/peak", pk);
  h5.write("/summary/t_end", std::vector<double>{10.0 + c.record_s});
  h5.create_group("/events");
  h5.set_attr("/events", "count", c.events.size());
  if (!c.events.empty()) {
    h5.write_strings("/events/name", c.events);
    h5.write("/events/t", std::vector<double>(c.events.size(), 1.0));
    h5.write_strings("/events/detail", std::vector<std::string>(c.events.size(), ""));
  }
  h5.create_group("/turning_points");
  h5.set_attr("/turning_points", "from_t_s", 10.0);
  h5.set_attr("/turning_points", "gate", 0.0);
  h5.write("/turning_points/load", c.turning_points);
  h5.set_attr("/turning_points/load", "unit", "N");
  write_synthetic_extras(h5, c);
  h5.close();
}

// A fixed load history with several nested cycles (N).
inline std::vector<double> sample_load_history() {
  std::vector<double> x;
  for (int k = 0; k < 50; ++k) {
    const double a = 1000.0 * (1 + k % 7);
    x.insert(x.end(), {20e3 + a, 20e3 - 0.5 * a, 20e3 + 0.3 * a, 20e3 - a});
  }
  return x;
}

// post.toml for the synthetic folders: one single-channel hotspot on "load".
inline std::string synthetic_post_toml(const std::string& extra_post = "") {
  return "[post]\n" + extra_post +
         "[[spectrum]]\nchannel = \"load\"\nrange_bins = { lo = 0.0, hi = 20.0e3, n = 20 }\n"
         "mean_bins = { lo = 0.0, hi = 40.0e3, n = 20 }\nfrom_to_bins = { lo = 0.0, hi = 40.0e3, n "
         "= 20 }\n"
         "[[sn_curve]]\nname = \"steel\"\nform = \"basquin\"\nstress_pa = 300.0e6\ncycles = 1.0e4\n"
         "slopes = [5.0]\nmodifiers = { surface = 0.9, life_reduction = 2.0 }\n"
         "[[hotspot]]\nname = \"lug\"\nchannel = \"load\"\npa_per_unit = 5.0e3\noffset_pa = 1.0e6\n"
         "sn_curve = \"steel\"\nmean_stress = { rule = \"soderberg\", yield_pa = 800.0e6 }\n"
         "del = { slope = 4.0, reference_cycles = 1.0e7 }\n"
         "[[polar]]\nname = \"load\"\nchannel = \"load\"\nheading_step_deg = 30.0\n"
         "[[envelope]]\nname = \"slide\"\nevent = \"first_slide\"\nheading_step_deg = 30.0\n"
         "speed_min_kn = 0.0\nspeed_step_kn = 10.0\nspeed_count = 2\n";
}

}  // namespace dicamp::test
