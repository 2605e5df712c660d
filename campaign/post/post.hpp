// Post-processing of a finished campaign (`dicamp post`, `dicamp report`): weighted rainflow
// spectra, hotspot damage and life, polar peak grids and operating envelopes, from the per-case
// result files. The algorithms are dicamp::postproc's; this layer reads post.toml and the case
// files and writes the CSV tables, SVG plots and post.h5 (README "Post-processing").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "postproc/batch_means.hpp"
#include "postproc/cycle_matrix.hpp"
#include "postproc/envelope.hpp"
#include "postproc/fatigue.hpp"
#include "postproc/miner_consistent.hpp"
#include "postproc/rainflow.hpp"
#include "postproc/rainflow_methods.hpp"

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
  std::string channel;  // stored channel counted for this hotspot
  double pa_per_unit =
      1.0;  // sigma = pa_per_unit * value + offset_pa (1, 0 for a derived Pa channel)
  double offset_pa = 0.0;
  std::string sn_curve;  // its name, as written
  std::size_t sn = 0;    // index into PostConfig::sn_curves
  postproc::MeanStressCorrection mean_stress;
  std::optional<postproc::DamageEquivalentParams> del;  // of the channel's ranges
  // consistent: Haibach's rule over the campaign's whole weighted spectrum (the per-case
  // damages of cases.csv stay original Miner: the consistent rule is not a sum over cases).
  postproc::MinerRule miner = postproc::MinerRule::original;
  postproc::ConsistentMinerParams consistent;
  std::string where;
};

enum class PeakStatistic { peak, max, min };

struct PostPolar {
  std::string name, channel;
  PeakStatistic statistic = PeakStatistic::peak;
  postproc::HeadingGrid headings;
  std::string where;
};

// What an envelope's grid is over: the case's heading and ship speed (the default), or the
// relative wind over the deck, direction and speed (postproc/wind_over_deck.hpp), from the
// case's true wind and ship speed.
enum class EnvelopeAxes { heading_speed, wind_over_deck };

// The static deck-motion limits a `dicamp quasistatic --limits` deck_limits.csv gives for one
// relative wind speed: on each ray the smallest governing limit over the wind directions (deg;
// 90 where no mode reaches zero below it) and its mode.
struct DeckLimitRow {
  double wind_kn = 0.0;
  double limit_deg[4] = {0, 0, 0, 0};  // roll_stbd, roll_port, pitch_up, pitch_down
  std::string mode[4];
};

// Reads such a file; InputError "<file>:<line>: ..." for a file that is not one.
std::vector<DeckLimitRow> read_deck_limits(const std::string& file);

// The calm combined roll-pitch boundary (deg, closed) of the deck_boundary.csv that
// `dicamp quasistatic --limits` writes beside deck_limits.csv: its rows of the smallest wind
// speed. Empty when there is no such file; InputError for one that is not one.
struct DeckBoundaryPoint {
  double roll_deg = 0.0, pitch_deg = 0.0;
};
std::vector<DeckBoundaryPoint> read_calm_deck_boundary(const std::string& file);

// The grid and display of an [[envelope]] (described in post_params.hpp). For wind_over_deck
// `headings` holds the relative wind directions and `speeds` the relative wind speeds.
struct EnvelopeForm {
  EnvelopeAxes axes = EnvelopeAxes::heading_speed;
  bool margin = false;  // also the worst margin (allowable - value) per cell, a channel limit's
  postproc::HeadingGrid headings;
  postproc::SpeedGrid speeds;
};

// A limit judged per case: an event occurred (first_slide, turnover, liftoff...), or a channel
// statistic above an allowable value.
struct PostEnvelope {
  std::string name;
  std::string event;    // non-empty: forbidden when the case has this event
  std::string channel;  // otherwise: forbidden when statistic(channel) > allowable
  PeakStatistic statistic = PeakStatistic::peak;
  double allowable = 0.0;
  EnvelopeAxes axes = EnvelopeAxes::heading_speed;
  bool margin = false;
  postproc::HeadingGrid headings;
  postproc::SpeedGrid speeds;
  std::string deck_limits;  // wind_over_deck: a `dicamp quasistatic --limits` deck_limits.csv
  std::vector<DeckLimitRow> deck_limit_rows;     // read from it
  std::vector<DeckBoundaryPoint> calm_boundary;  // from deck_boundary.csv beside it
  std::vector<std::string> group_by;  // campaign axes (or "phase"): one chart per their levels
  std::string where, deck_limits_where, group_by_where;
};

struct PostConfig {
  std::string path;
  std::string text;
  postproc::ResidualMode residual = postproc::ResidualMode::half_cycles;
  postproc::CountingMethod method = postproc::CountingMethod::astm;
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
  // The design-life damage's 95% interval from the cases' record batches (README "Precision of
  // the design-life damage"); not estimated() for the consistent Miner rule.
  postproc::SumInterval life_interval;
};
inline constexpr double kIntervalConfidence = 0.95;

// One campaign limit as a case recorded it (/limits): the channel, its bounds, the case's
// extremes and whether it broke them.
struct CaseLimit {
  std::string channel;
  double min = 0.0, max = 0.0, value_min = 0.0, value_max = 0.0;
  bool exceeded = false;
};

struct CaseFacts {
  std::string id, file, levels, phases, sea_state;
  double weight = 0.0, heading_deg = 0.0, speed_kn = 0.0;
  // The true wind (/case; NaN in results written before it) and the relative wind over the
  // deck it gives with speed_kn (from 0 = on the bow, + from starboard).
  double true_wind_kn = 0.0, true_wind_from_deg = 0.0;
  double relative_wind_kn = 0.0, relative_wind_from_deg = 0.0;
  // Peak |ship roll| and |ship pitch| of the case (/summary ship.roll_deg, ship.pitch_deg; NaN
  // without them), set when an envelope states deck-motion limits.
  double ship_roll_peak_deg = 0.0, ship_pitch_peak_deg = 0.0;
  double ship_roll_significant_deg = 0.0, ship_pitch_significant_deg = 0.0;  // 2 sigma
  double repeats_per_year = 0.0;    // how often its record repeats in a year of service
  double record_s = 0.0;            // its counted record (after the ramp-in, s)
  std::vector<double> damage_life;  // per hotspot, design-life damage of this case
  // Per hotspot, that damage's variance from its record's batches (0: none); the campaign's
  // interval sums these.
  std::vector<double> damage_variance_life;
  std::vector<std::string> events;
  std::vector<CaseLimit> limits;  // empty when the campaign states none
  // Of the run that wrote the result (/run; "" where the file has none): the report's provenance.
  std::string dicamp_version, model_revision;
};

struct PolarResult {
  std::string name, channel, unit;
  std::vector<std::string> groups;  // sea states, sorted
  postproc::PolarGrid grid;
};

struct EnvelopeResult {
  std::string name, what, unit;  // unit: of the channel (its margins), "" for an event
  EnvelopeAxes axes = EnvelopeAxes::heading_speed;
  std::vector<std::string> groups;
  std::vector<postproc::OperatingEnvelope> per_group;
  std::vector<postproc::MarginEnvelope> margins;  // per group, when the envelope asks for them
  std::string deck_limits_file;
  std::vector<DeckLimitRow> deck_limits;  // from the envelope's deck_limits file
  std::vector<DeckBoundaryPoint> calm_boundary;
  // Per group: the largest ship roll and pitch peaks of its cases (deg), beside the limits.
  std::vector<double> roll_peak_deg, pitch_peak_deg;
  std::vector<double> roll_significant_deg, pitch_significant_deg;  // largest 2 sigma per group
};

struct FailedCase {
  std::string id, termination, error;
};

// A finished result that post did not use: its file is missing, has another size than the
// store recorded, or fails the store's checksum.
struct ExcludedCase {
  std::string id, file, reason;
  double weight = 0.0;  // the plan's weight
};

struct PostOptions {
  // The campaign whose weights, exposure and design life apply: "" = the file the store records
  // (the one `dicamp run` last planned), read as it is now.
  std::string campaign_path;
  // Use the verified results only and state the excluded weight share, instead of failing.
  bool allow_missing = false;
  // Further output folders of the same campaign read together with the first (the folders of
  // `dicamp run --shard I/N`): one plan, each case from the one folder that has it.
  std::vector<std::string> more_dirs;
};

struct PostResult {
  std::string dir, campaign;
  std::string campaign_path, campaign_hash;  // the campaign post planned ("" without a store)
  bool weights_from_plan = false;            // false: from the result files (no store)
  double cycles_per_year = 0.0, design_life_cycles = 0.0, design_life_years = 0.0;
  std::size_t cases_total = 0;  // in the campaign (or files found)
  std::vector<FailedCase> failed;
  std::size_t pending = 0;
  std::vector<ExcludedCase> excluded;  // damaged or missing results, not used
  std::size_t not_in_campaign = 0;  // results in the folder whose case the campaign no longer has
  double weight_total = 0.0;        // of the campaign's cases
  double weight_read = 0.0;         // of the cases read
  double verify_seconds = 0.0;      // size and checksum checks of the results
  std::vector<CaseFacts> cases;     // the cases read
  std::vector<SpectrumResult> spectra;
  std::vector<HotspotResult> hotspots;
  std::vector<PolarResult> polars;
  std::vector<EnvelopeResult> envelopes;
  double seconds = 0.0;
};

// Reads every finished case of the folder: with a store, the campaign's cases (planned from
// the campaign file as it now stands: weights, exposure, design life) whose rows are done, each
// result checked against the store (size, then checksum) before it is read; without a store,
// cases/*.h5 with the weights they carry, each checked against its seal (h5_io.hpp) first. Opens
// nothing for writing. InputError for an unknown channel (checked against the first case), an empty
// campaign, a missing campaign file.
PostResult run_post(const std::string& dir, const PostConfig& config,
                    const PostOptions& options = {});

// The damaged-result summary line ("" when none): "post: 2 of 48 results damaged or missing
// (weight share 4.1667 %), not used: <id> (<file>: <reason>); ...".
std::string excluded_summary(const PostResult& result);

// The weight share of the cases read (1 without a store and nothing excluded); NaN where it
// cannot be known: a folder without a store whose excluded files held their own weights.
double weight_read_share(const PostResult& result);

// Writes the output set <parent>/post/ (CSV, SVG, post.h5, MANIFEST) as a whole: built in a
// temporary folder beside it and swapped in with one rename, so a killed post leaves the
// previous complete set (or none). `parent` "" = the campaign folder. Returns the files written.
std::vector<std::string> write_post_outputs(const PostResult& result, const PostConfig& config,
                                            const std::string& parent = "");

}  // namespace dicamp::campaign
