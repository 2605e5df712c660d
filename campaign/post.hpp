// Post-processing of a finished campaign (`dicamp post`, `dicamp report`): weighted rainflow
// spectra, hotspot damage and life, polar peak grids and operating envelopes, from the per-case
// result files. The algorithms are dicamp::postproc's; this layer reads post.toml and the case
// files and writes the CSV tables, SVG plots and post.h5 (README "Post-processing").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "postproc/cycle_matrix.hpp"
#include "postproc/envelope.hpp"
#include "postproc/fatigue.hpp"
#include "postproc/rainflow.hpp"

namespace dicamp::campaign {

// ---- post.toml --------------------------------------------------------------------------------

struct PostSpectrum {
  std::string channel;  // a stored /turning_points/<channel> (fatigue or derived channel)
  postproc::BinSpec range, mean;
  std::optional<postproc::BinSpec> levels;  // from/to matrix when given
  std::string where;                        // "post.toml:12: spectrum[0].channel" for messages
};

struct PostSnCurve {
  std::string name;
  postproc::SnCurve curve;
  postproc::SnModifiers modifiers;
};

struct PostHotspot {
  std::string name;
  std::string channel;       // stored channel counted for this hotspot
  double pa_per_unit = 1.0;  // sigma = pa_per_unit * value + offset_pa (1, 0 for a derived Pa channel)
  double offset_pa = 0.0;
  std::size_t sn = 0;        // index into PostConfig::sn_curves
  postproc::MeanStressCorrection mean_stress;
  std::optional<postproc::DamageEquivalentParams> del;  // of the channel's ranges
  std::string where;
};

enum class PeakStatistic { peak, max, min };

struct PostPolar {
  std::string name, channel;
  PeakStatistic statistic = PeakStatistic::peak;
  postproc::HeadingGrid headings;
  std::string where;
};

// A limit judged per case: an event occurred (first_slide, turnover, liftoff...), or a channel
// statistic above an allowable value.
struct PostEnvelope {
  std::string name;
  std::string event;    // non-empty: forbidden when the case has this event
  std::string channel;  // otherwise: forbidden when statistic(channel) > allowable
  PeakStatistic statistic = PeakStatistic::peak;
  double allowable = 0.0;
  postproc::HeadingGrid headings;
  postproc::SpeedGrid speeds;
  std::string where;
};

struct PostConfig {
  std::string path;
  std::string text;
  postproc::ResidualMode residual = postproc::ResidualMode::half_cycles;
  std::optional<double> cycles_per_year;     // override of the campaign's embarked cycles/year
  std::optional<double> design_life_cycles;  // override of the campaign's design-life cycles
  int worst_cases = 10;
  std::vector<PostSpectrum> spectra;
  std::vector<PostSnCurve> sn_curves;
  std::vector<PostHotspot> hotspots;
  std::vector<PostPolar> polars;
  std::vector<PostEnvelope> envelopes;
};

// Throws InputError "post.toml:12: hotspot[0].sn_curve = \"x\": unknown S-N curve ...".
PostConfig read_post_config(const std::string& path);

// ---- results ----------------------------------------------------------------------------------

struct SpectrumResult {
  std::string channel, unit;
  postproc::CycleMatrix range_mean_year, range_mean_life;
  std::optional<postproc::CycleMatrix> from_to_year, from_to_life;
  std::vector<postproc::ExceedancePoint> exceedance_life;  // from the cycles, not the bins
};

struct HotspotResult {
  std::string name, channel;
  postproc::DamageResult year, life;  // cycles in DamageResult: weighted cycle counts
  double life_years = 0.0;            // design life / damage (inf: no damage)
  double life_cycles = 0.0;           // in embarked cycles
  double del = 0.0;                   // damage-equivalent range over the design life (NaN: none)
};

struct CaseFacts {
  std::string id, file, levels, phases, sea_state;
  double weight = 0.0, heading_deg = 0.0, speed_kn = 0.0;
  double repeats_per_year = 0.0;  // how often its record repeats in a year of service
  std::vector<double> damage_life;  // per hotspot, design-life damage of this case
  std::vector<std::string> events;
};

struct PolarResult {
  std::string name, channel, unit;
  std::vector<std::string> groups;  // sea states, sorted
  postproc::PolarGrid grid;
};

struct EnvelopeResult {
  std::string name, what;
  std::vector<std::string> groups;
  std::vector<postproc::OperatingEnvelope> per_group;
};

struct FailedCase {
  std::string id, termination, error;
};

struct PostResult {
  std::string dir, campaign;
  double cycles_per_year = 0.0, design_life_cycles = 0.0, design_life_years = 0.0;
  std::size_t cases_total = 0;  // in the store (or files found)
  std::vector<FailedCase> failed;
  std::size_t pending = 0;
  std::vector<CaseFacts> cases;  // the cases read
  std::vector<SpectrumResult> spectra;
  std::vector<HotspotResult> hotspots;
  std::vector<PolarResult> polars;
  std::vector<EnvelopeResult> envelopes;
  double seconds = 0.0;
};

// Reads every finished case of the folder (the store's done rows, or cases/*.h5 without a
// store). InputError for an unknown channel (checked against the first case), an empty campaign.
PostResult run_post(const std::string& dir, const PostConfig& config);

// Writes dir/post/*.csv, dir/post/*.svg and dir/post.h5; returns the files written.
std::vector<std::string> write_post_outputs(const PostResult& result, const PostConfig& config);

// One self-contained HTML page (inline SVG, tables) from a post result.
std::string render_report(const PostResult& result, const PostConfig& config);

}  // namespace dicamp::campaign
