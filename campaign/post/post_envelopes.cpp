// Post's envelopes and polars (README "Post-processing"): what each case contributes (its
// summary statistics, events and ship motion) and the charts formed from all cases, by sea
// state and configuration, on a heading-speed or a wind-over-deck grid.
#include "campaign/post/post_envelopes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/post/post_groups.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::post_detail {
namespace {

using namespace dicamp::postproc;
using namespace result_schema;

double statistic(PeakStatistic s, std::size_t i, const std::vector<double>& peak,
                 const std::vector<double>& mx, const std::vector<double>& mn) {
  switch (s) {
    case PeakStatistic::max:
      return mx[i];
    case PeakStatistic::min:
      return mn[i];
    case PeakStatistic::peak:
      break;
  }
  return peak[i];
}

}  // namespace

// Envelopes and polars: the case's summary statistics and events (and, from the first case,
// the polars' units).
CaseEnvelopeData envelope_data(const H5Reader& r, const PostConfig& cfg, CaseFacts& c,
                               PostResult& res) {
  CaseEnvelopeData ed;
  if (cfg.polars.empty() && cfg.envelopes.empty()) return ed;
  const auto names = r.read_strings(kSummaryChannel.path);
  const auto peak = r.read_doubles(kSummaryPeak.path), mx = r.read_doubles(kSummaryMax.path),
             mn = r.read_doubles(kSummaryMin.path);
  const auto sd =
      r.exists(kSummaryStd.path) ? r.read_doubles(kSummaryStd.path) : std::vector<double>{};
  auto value_of = [&](const std::string& ch, PeakStatistic st) {
    const auto it = std::find(names.begin(), names.end(), ch);
    if (it == names.end()) return std::numeric_limits<double>::quiet_NaN();
    return statistic(st, static_cast<std::size_t>(it - names.begin()), peak, mx, mn);
  };
  for (const auto& p : cfg.polars) ed.polar_value.push_back(value_of(p.channel, p.statistic));
  c.ship_roll_peak_deg = value_of("ship.roll_deg", PeakStatistic::peak);
  c.ship_pitch_peak_deg = value_of("ship.pitch_deg", PeakStatistic::peak);
  // The significant amplitude of a narrow-band Gaussian record is 2 sigma (the mean of the
  // highest third of its Rayleigh-distributed amplitudes [LEWIS89]).
  const auto significant = [&](const std::string& ch) {
    const auto it = std::find(names.begin(), names.end(), ch);
    const auto i = static_cast<std::size_t>(it - names.begin());
    return it == names.end() || i >= sd.size() ? std::numeric_limits<double>::quiet_NaN()
                                               : 2.0 * sd[i];
  };
  c.ship_roll_significant_deg = significant("ship.roll_deg");
  c.ship_pitch_significant_deg = significant("ship.pitch_deg");
  for (const auto& e : cfg.envelopes) {
    ed.limit_value.push_back(e.channel.empty() ? 0.0 : value_of(e.channel, e.statistic));
    ed.event_seen.push_back(!e.event.empty() &&
                            std::find(c.events.begin(), c.events.end(), e.event) != c.events.end());
  }
  if (res.polars.empty())
    for (const auto& p : cfg.polars) {
      PolarResult pr;
      pr.name = p.name;
      pr.channel = p.channel;
      if (r.exists(kSummaryUnit.path)) {
        const auto units = r.read_strings(kSummaryUnit.path);
        const auto it = std::find(names.begin(), names.end(), p.channel);
        if (it != names.end()) pr.unit = units[static_cast<std::size_t>(it - names.begin())];
      }
      res.polars.push_back(pr);
    }
  return ed;
}

namespace {

std::string envelope_what(const PostEnvelope& pe) {
  if (!pe.event.empty()) return "no " + pe.event + " event";
  return std::string(pe.statistic == PeakStatistic::peak  ? "peak"
                     : pe.statistic == PeakStatistic::max ? "max"
                                                          : "min") +
         " " + pe.channel + " <= " + core::significant_text(pe.allowable, 6);
}

// Where a case falls on an envelope's grid: (heading, ship speed) or (relative wind direction,
// relative wind speed). A wind-over-deck envelope needs the case's true wind.
std::pair<double, double> envelope_point(const PostEnvelope& pe, const CaseFacts& c) {
  if (pe.axes == EnvelopeAxes::heading_speed) return {c.heading_deg, c.speed_kn};
  if (std::isnan(c.true_wind_kn) || std::isnan(c.true_wind_from_deg))
    throw RunError(c.file +
                   ": /case has no true_wind_speed_kn (a result of a dicamp before "
                   "wind-over-deck envelopes), needed by " +
                   pe.where + ": run the campaign again into a new folder");
  return {c.relative_wind_from_deg, c.relative_wind_kn};
}

// The unit of a summary channel, from the first case's /summary/unit ("" if it has none).
std::string channel_unit(const std::string& channel, const PostResult& res) {
  if (res.cases.empty()) return "";
  const H5Reader r(res.cases.front().file);
  if (!r.exists(kSummaryUnit.path)) return "";
  const auto names = r.read_strings(kSummaryChannel.path),
             units = r.read_strings(kSummaryUnit.path);
  const auto it = std::find(names.begin(), names.end(), channel);
  return it == names.end() || units.size() != names.size()
             ? ""
             : units[static_cast<std::size_t>(it - names.begin())];
}

// The deck-motion limits an envelope states, and per chart (sea state and configuration) its
// cases' largest ship roll and pitch peaks and significant amplitudes (NaN where the cases
// store no ship motion).
void deck_limits_beside(const PostEnvelope& pe, const PostResult& res,
                        const std::vector<std::string>& labels, EnvelopeResult& er) {
  er.deck_limits_file = pe.deck_limits;
  er.deck_limits = pe.deck_limit_rows;
  er.calm_boundary = pe.calm_boundary;
  const auto larger = [](double a, double b) {
    return std::isnan(a) ? b : std::isnan(b) ? a : std::max(a, b);
  };
  for (const std::string& g : er.groups) {
    double roll = std::numeric_limits<double>::quiet_NaN(), pitch = roll, roll_sig = roll,
           pitch_sig = roll;
    for (std::size_t i = 0; i < res.cases.size(); ++i) {
      if (labels[i] != g) continue;
      const CaseFacts& c = res.cases[i];
      roll = larger(roll, c.ship_roll_peak_deg);
      pitch = larger(pitch, c.ship_pitch_peak_deg);
      roll_sig = larger(roll_sig, c.ship_roll_significant_deg);
      pitch_sig = larger(pitch_sig, c.ship_pitch_significant_deg);
    }
    er.roll_peak_deg.push_back(roll);
    er.pitch_peak_deg.push_back(pitch);
    er.roll_significant_deg.push_back(roll_sig);
    er.pitch_significant_deg.push_back(pitch_sig);
  }
}

}  // namespace

// Polars and envelopes, grouped by sea state.
void polars_and_envelopes(const PostConfig& cfg, const std::vector<CaseEnvelopeData>& env_data,
                          PostResult& res) {
  std::set<std::string> group_set;
  for (const auto& c : res.cases) group_set.insert(c.sea_state);
  const std::vector<std::string> groups(group_set.begin(), group_set.end());
  auto group_of = [&](const std::string& g) {
    return static_cast<int>(std::lower_bound(groups.begin(), groups.end(), g) - groups.begin());
  };
  for (std::size_t p = 0; p < cfg.polars.size(); ++p) {
    std::vector<PeakRecord> recs;
    for (std::size_t i = 0; i < res.cases.size(); ++i)
      recs.push_back({group_of(res.cases[i].sea_state), res.cases[i].heading_deg,
                      res.cases[i].speed_kn, env_data[i].polar_value[p]});
    res.polars[p].groups = groups;
    res.polars[p].grid =
        polar_peak_grid(recs, static_cast<int>(groups.size()), cfg.polars[p].headings);
  }
  for (std::size_t e = 0; e < cfg.envelopes.size(); ++e) {
    const PostEnvelope& pe = cfg.envelopes[e];
    EnvelopeResult er;
    er.name = pe.name;
    er.what = envelope_what(pe);
    er.unit = pe.channel.empty() ? "" : channel_unit(pe.channel, res);
    er.axes = pe.axes;
    const std::vector<std::string> labels = envelope_group_labels(pe, res.cases);
    const std::set<std::string> label_set(labels.begin(), labels.end());
    er.groups.assign(label_set.begin(), label_set.end());
    for (std::size_t g = 0; g < er.groups.size(); ++g) {
      std::vector<LimitRecord> recs;
      std::vector<MarginRecord> margins;
      for (std::size_t i = 0; i < res.cases.size(); ++i) {
        if (labels[i] != er.groups[g]) continue;
        const auto [x, v] = envelope_point(pe, res.cases[i]);
        if (!pe.event.empty()) {
          recs.push_back({x, v, !env_data[i].event_seen[e]});
          continue;
        }
        recs.push_back(limit_record(x, v, env_data[i].limit_value[e], pe.allowable));
        margins.push_back({x, v, pe.allowable - env_data[i].limit_value[e]});
      }
      er.per_group.push_back(operating_envelope(recs, pe.headings, pe.speeds));
      if (pe.margin) er.margins.push_back(margin_envelope(margins, pe.headings, pe.speeds));
    }
    if (!pe.deck_limits.empty()) deck_limits_beside(pe, res, labels, er);
    res.envelopes.push_back(std::move(er));
  }
}

}  // namespace dicamp::campaign::post_detail
