// Campaign planning: a campaign file (README "Campaigns") is a case-file template plus factor
// axes whose levels set dotted keys of the template, the aircraft file or the ship file, each
// level with a probability, optional `when` conditions on the phase and on earlier axes, and
// operating phases with their time per cycle. plan_campaign() expands it into the distinct
// resolved cases, each with a weight, an exposure, a stable id and a wave seed.
//
// Identity: a case's id is the FNV-1a 64 hash of its resolved parameters as the case reader
// reads them (config/parameter_log.hpp: every value, defaults included, the aircraft and ship
// files' values, read files by content), the campaign seed and the model revision; its wave seed
// is derived from the campaign seed and the id only, so results never depend on the order in
// which cases are planned or run. Combinations that resolve to the same parameters are one case
// whose weight is the sum of theirs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "campaign/config/case_config.hpp"
#include "campaign/plan/record_length.hpp"

namespace dicamp::campaign {

namespace plan_detail {
struct PlanSource;
}

struct PlannedCase {
  std::string id;  // 16 lower-case hex digits
  std::uint64_t wave_seed = 0;
  double weight = 0.0;  // sum over its combinations of (product of p) x phase time share
  double exposure_s_per_cycle = 0.0;  // sum of (product of p) x phase time (s per on-deck cycle)
  int combinations = 0;               // how many factor combinations resolved to this case
  std::string phases;                 // contributing phases, "launch_1+recovery_2"
  std::vector<std::string> levels;    // per axis, the level of the first combination ("-": n/a)
  double duration_s = 0.0, ramp_s = 0.0;
  // The record of the case its results carry (/case/toml): the resolved case file (TOML),
  // relative paths against the campaign; the solver's case is read over the parsed files
  // (read_planned_case), not from this text.
  std::string case_text;
  int aircraft_text = -1;  // index into CampaignPlan::resolved_files; -1: the base file
  int ship_text = -1;
  // Its first combination: the level of each axis (-1: not applied) and the phase.
  std::vector<int> chosen;
  std::size_t phase = 0;
};

struct PlannedPhase {
  std::string name;
  double time_s = 0.0;
  double share = 0.0;  // time_s / sum of phase times
  double p_sum = 0.0;  // sum over this phase's combinations of the product of p (1)
  std::size_t combinations = 0;
};

struct PlannedAxis {
  std::string name;
  std::vector<std::string> levels;
  std::vector<double> p;
  std::string when;        // "" or a description of the condition
  std::size_t active = 0;  // combinations in which the axis applies
};

struct Limit {
  std::string channels;  // glob patterns
  double min = -1e300, max = 1e300;
};

// A derived channel, formed sample by sample inside each case run as
// value = offset + sum_k factor_k * channel_k and stored as /turning_points/<name> like a fatigue
// channel: the hotspot stress sigma = a F_radial + b F_vertical + c of two loads cannot be
// rebuilt from the two channels' separate turning points (cycles of a sum are not sums of
// cycles), so it is counted from its own signal.
struct DerivedChannel {
  std::string name;
  std::string unit;
  std::vector<std::pair<std::string, double>> terms;  // (channel, factor), file order
  double offset = 0.0;
  double gate = 0.0;  // turning-point gate in the derived channel's unit
  std::string where;  // "campaign.toml:12: campaign.derived[0]" for messages
};

struct CampaignPlan {
  std::string path;  // the campaign file
  std::string name;
  std::string config_text;  // the file's bytes
  std::string config_hash;  // fnv1a64:... of config_text
  std::uint64_t seed = 0;
  double cycles_per_year = 480.0;
  double design_life_cycles = 12000.0;
  std::string fatigue_channels;  // turning points stored for these (globs)
  double fatigue_gate = 0.0;
  std::string timeseries_channels;  // time series stored for these ("" none)
  // With peak_window_s > 0 only the windows of that length around the peaks of peak_channels
  // are stored (Dynaface practice: the 40 s around each peak event).
  double peak_window_s = 0.0;
  std::string peak_channels;
  std::vector<Limit> limits;
  std::vector<DerivedChannel> derived;
  RecordLength record_length;       // [campaign.record_length]: fixed unless it says converged
  std::string record_length_where;  // "campaign.toml:30: campaign.record_length.channels"
  std::vector<PlannedPhase> phases;
  std::vector<PlannedAxis> axes;
  std::size_t combinations = 0;
  std::vector<PlannedCase> cases;           // distinct cases, sorted by id
  std::vector<std::string> resolved_files;  // resolved aircraft/ship TOML texts (overridden only)
  std::string case_virtual_path;  // path the template is read at (the campaign's directory)
  // The campaign file as parsed and its overrides, to read the cases again (planner.hpp).
  std::shared_ptr<const plan_detail::PlanSource> source;
  // Set by shard_of: this plan holds shard `shard` ("I/N") of the campaign's cases only.
  std::string shard;
  double simulated_s() const;
};

// `--shard I/N` (0 <= I < N <= 100000): the cases whose id's FNV-1a 64 is I modulo N, a
// partition that depends on the ids alone, so it is the same on every resume and every machine,
// and the N shards together are the campaign. InputError for a malformed spec.
struct Shard {
  std::uint64_t index = 0, count = 1;
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
Shard parse_shard(const std::string& spec);
CampaignPlan shard_of(const CampaignPlan& plan, const Shard& shard);

struct PlanOptions {
  // Also read the template's own values where every phase or level replaces them (a bad value
  // there reaches no case, but is still bad input, named at the template's line). Every
  // combination is read in any case: its id is its parameters as read.
  bool validate = true;
};

// Throws InputError "campaign.toml:12: axis[0].levels[2].p = 0.3: ..." on bad input.
CampaignPlan plan_campaign(const std::string& path, const PlanOptions& options = {});

// The case of `c` read from memory: read_case over the campaign's template and the aircraft
// and ship files as they are, with its phase's and levels' values where it reads those keys
// (toml_overlay.hpp), every key checked (finish()). No text is parsed and no file written (no
// scratch folder that ranks with equal PIDs could share). InputError names the file and line.
CaseSpec read_planned_case(const CampaignPlan& plan, const PlannedCase& c);

// A case's id (README "Case identity") from its parameters as read: the canonical dump
// (parameter_log.hpp) less the case's name, wave seed and file names, hashed with the campaign
// seed and the model revision (and, for a converged record length, its settings:
// record_length_identity).
std::uint64_t case_identity(ParameterLog log, std::uint64_t campaign_seed,
                            const std::string& record_length = "");

// Wave seed of a case: splitmix64 of the campaign seed and the id (<= 2^62, as case seeds are
// non-negative TOML integers).
std::uint64_t derive_wave_seed(std::uint64_t campaign_seed, std::uint64_t id);

}  // namespace dicamp::campaign
