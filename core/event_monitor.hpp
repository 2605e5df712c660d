// The events of a run (lift-off, tire slide, touchdown, first slide, turnover, pitchback, limit
// exceedances) judged sample by sample from the channel values, for Simulation::run_from().
// Private to core/simulation.cpp; a header of its own to keep that file readable.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/simulation.hpp"
#include "core/validation.hpp"

namespace dicamp::core::detail {

inline constexpr int kEventWheelChannels =
    6;  // fz, fx, fy, deflection, lateral_deflection, sliding

// The events a run reports (each once) and its blow-up and limit stops, judged sample by sample
// from the channel values: the state the output callback of run_from() carries between samples.
class EventMonitor {
 public:
  struct Inputs {
    const AircraftModel* model;
    const SimulationOptions* options;
    const ChannelRegistry* channels;
    const std::vector<std::string>* wheel_names;
    int wheel_channel, slide_channel, roll_rel_channel, nose_station;
    double stats_from;
    bool descent;
  };

  EventMonitor(const Inputs& in, std::span<const double> initial_values) : in_(in) {
    const std::size_t n = in.wheel_names->size();
    lifted_.assign(n, false);
    slid_.assign(n, false);
    in_contact_.assign(n, false);
    for (std::size_t w = 0; w < n; ++w) in_contact_[w] = initial_values[wheel_base(w)] > 0.0;
    add_limit_checks();
  }

  // One output sample: events, statistics (after the ramp-in), limit checks.
  void on_sample(double t, std::span<const double> values, SimulationSummary& summary) {
    // Blow-up: a case that capsizes or falls through the deck ends, marked failed.
    const double roll = std::abs(values[static_cast<std::size_t>(in_.roll_rel_channel)]);
    if (stop_reason.empty() && roll > 60.0)
      stop_reason = "blow-up: relative roll " + number_text(roll) + " deg > 60 deg";
    wheel_events(t, values, summary);
    const auto [nose_up, others_down] = nose_and_others();
    if (t < in_.stats_from - 1e-12) return;
    const int nc = in_.channels->size();
    for (int c = 0; c < nc; ++c)
      summary.stats[static_cast<std::size_t>(c)].add(t, values[static_cast<std::size_t>(c)]);
    attitude_events(t, values, roll, nose_up, others_down, summary);
    limit_events(t, values, summary);
  }

  std::string stop_reason;

 private:
  struct Check {
    int channel;
    double allowable;
  };

  std::size_t wheel_base(std::size_t w) const {
    return static_cast<std::size_t>(in_.wheel_channel) + kEventWheelChannels * w;
  }

  // Limit checks: (channel index, allowable) pairs, each reported once.
  void add_limit_checks() {
    const AircraftLimits& lim = in_.model->limits;
    auto add = [&](const std::string& pattern, double allowable) {
      if (allowable > 0)
        for (int c : in_.channels->select(pattern)) checks_.push_back({c, allowable});
    };
    add("aircraft.roll_rel_deg", lim.roll_rel_deg);
    add("aircraft.pitch_rel_deg", lim.pitch_rel_deg);
    add("gear.*.oleo.force", lim.oleo_force_n);
    add("tire.*.fz", lim.tire_fz_n);
    add("tire.*.lateral_deflection", lim.tire_lateral_deflection_m);
    add("probe.radial", lim.probe_radial_n);
    add("probe.vertical", lim.probe_vertical_n);
    add("lashing.*.tension", lim.lashing_n);
    exceeded_.assign(checks_.size(), false);
  }

  void wheel_events(double t, std::span<const double> values, SimulationSummary& summary) {
    const auto& names = *in_.wheel_names;
    for (std::size_t w = 0; w < names.size(); ++w) {
      const std::size_t base = wheel_base(w);
      const bool contact = values[base] > 0.0;
      if (!lifted_[w] && in_contact_[w] && !contact) {
        lifted_[w] = true;
        summary.events.push_back({"lift_off", t, names[w]});
      }
      in_contact_[w] = contact;
      if (!slid_[w] && values[base + 5] > 0.5 && t >= in_.stats_from) {
        slid_[w] = true;
        summary.events.push_back({"tire_slide", t, names[w]});
      }
    }
    if (in_.descent && !touchdown_reported_) {
      for (std::size_t w = 0; w < names.size(); ++w) {
        if (in_contact_[w]) {
          summary.events.push_back({"touchdown", t, names[w]});
          touchdown_reported_ = true;
          break;
        }
      }
    }
  }

  // Pitchback = the nose gear LIFTS OFF with the others on the deck: in a landing the nose is
  // still in the air at the first main-wheel contact, which is no pitchback.
  std::pair<bool, bool> nose_and_others() {
    bool nose_up = in_.nose_station >= 0, others_down = false;
    const auto& stations = in_.model->stations;
    for (std::size_t i = 0, w = 0; i < stations.size(); ++i)
      for (int j = 0; j < stations[i].wheels; ++j, ++w) {
        if (static_cast<int>(i) == in_.nose_station)
          nose_up = nose_up && !in_contact_[w];
        else
          others_down = others_down || in_contact_[w];
      }
    nose_landed_ = nose_landed_ || (in_.nose_station >= 0 && !nose_up);
    return {nose_up && nose_landed_, others_down};
  }

  void attitude_events(double t, std::span<const double> values, double roll, bool nose_up,
                       bool others_down, SimulationSummary& summary) {
    const double slide = values[static_cast<std::size_t>(in_.slide_channel)];
    if (!slide_reported_ && slide > in_.options->slide_threshold_m) {
      slide_reported_ = true;
      summary.events.push_back(
          {"first_slide", t, "footprint moved " + number_text(slide) + " m over the deck"});
    }
    if (!turnover_reported_ && roll > in_.model->limits.turnover_roll_deg) {
      turnover_reported_ = true;
      summary.events.push_back({"turnover", t, "relative roll " + number_text(roll) + " deg"});
    }
    if (!pitchback_reported_ && nose_up && others_down) {
      pitchback_reported_ = true;
      summary.events.push_back(
          {"pitchback", t,
           in_.model->stations[static_cast<std::size_t>(in_.nose_station)].name + " off the deck"});
    }
  }

  void limit_events(double t, std::span<const double> values, SimulationSummary& summary) {
    const ChannelRegistry& channels = *in_.channels;
    for (std::size_t k = 0; k < checks_.size(); ++k) {
      const double v = std::abs(values[static_cast<std::size_t>(checks_[k].channel)]);
      if (!exceeded_[k] && v > checks_[k].allowable) {
        exceeded_[k] = true;
        const std::string what = channels[checks_[k].channel].name + " = " + number_text(v) + " " +
                                 channels[checks_[k].channel].unit + " > allowable " +
                                 number_text(checks_[k].allowable);
        summary.events.push_back({"limit_exceeded", t, what});
        if (in_.options->stop_on_limit && stop_reason.empty())
          stop_reason = "limit exceeded: " + what;
      }
    }
  }

  Inputs in_;
  std::vector<bool> lifted_, slid_, in_contact_;
  bool slide_reported_ = false, turnover_reported_ = false, pitchback_reported_ = false;
  bool touchdown_reported_ = false;
  bool nose_landed_ = false;  // the nose gear has been on the deck (pitchback needs it to lift)
  std::vector<Check> checks_;
  std::vector<bool> exceeded_;
};

}  // namespace dicamp::core::detail
