// The layout of a case result file, <out>/cases/<ab>/<id>.h5 (README "HDF5 layout"): every
// group, dataset and attribute of it named once, with the unit of its values. The writer
// (campaign/run/result_writer.cpp) and every reader (post, the run's store recovery) spell the
// layout through these constants only, so that a renamed or added object is one edit here; the
// /case group has one writer and one reader (write_result_case, read_result_case).
//
// Units: "" text (or a name); "1" a dimensionless number; "channel" the unit of the channel the
// value belongs to (/summary/unit, or the dataset's `unit` attribute); "count", "index" integers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dicamp::campaign {
class H5Writer;
class H5Reader;
}  // namespace dicamp::campaign

namespace dicamp::campaign::result_schema {

// A group or dataset, by its absolute path.
struct Object {
  const char* path;
  const char* unit;
};

// An attribute: the object it sits on and its name.
struct Attr {
  const char* object;
  const char* name;
  const char* unit;
};

// ---- files ------------------------------------------------------------------------------------

inline constexpr const char* kCasesFolder = "cases";  // under the output folder
inline constexpr const char* kExtension = ".h5";

// cases/<first two hex digits>/<id>.h5: 256 folders, so that 100,000 results are ~400 per
// folder, not 100,000 in one (directory operations on parallel file systems slow with size).
inline std::string result_file_rel(const std::string& id) {
  return std::string(kCasesFolder) + "/" + id.substr(0, 2) + "/" + id + kExtension;
}

// ---- root attributes: what the case is --------------------------------------------------------

inline constexpr const char* kRoot = "/";
inline constexpr const char* kFormatValue = "dicamp case result 1";
inline constexpr Attr kFormat{kRoot, "format", ""};
inline constexpr Attr kCaseId{kRoot, "case_id", ""};
inline constexpr Attr kCampaign{kRoot, "campaign", ""};
inline constexpr Attr kWaveSeed{kRoot, "wave_seed", "1"};
inline constexpr Attr kWeight{kRoot, "weight", "1"};
inline constexpr Attr kCyclesPerYear{kRoot, "cycles_per_year",
                                     "cycles/year"};  // weight x the campaign's
inline constexpr Attr kCyclesDesignLife{kRoot, "cycles_design_life",
                                        "cycles"};  // weight x the campaign's
inline constexpr Attr kExposure{kRoot, "exposure_s_per_cycle", "s/cycle"};
inline constexpr Attr kPhases{kRoot, "phases", ""};  // "launch_1+recovery_2"
inline constexpr Attr kAircraft{kRoot, "aircraft", ""};
inline constexpr Attr kShip{kRoot, "ship", ""};
inline constexpr Attr kLevels{kRoot, "levels", ""};                 // "axis=level,axis=level"
inline constexpr Attr kContentDigest{kRoot, "content_digest", ""};  // "fnv1a64sum:<16 hex>"

// ---- /inputs: the resolved input files ----------------------------------------------------------

inline constexpr Object kInputs{"/inputs", ""};
inline constexpr Object kCaseToml{"/inputs/case_toml", ""};
inline constexpr Object kAircraftToml{"/inputs/aircraft_toml", ""};  // when a level changed it
inline constexpr Object kShipToml{"/inputs/ship_toml", ""};          // when a level changed it

// ---- /summary: per channel (registry order), after the ramp-in; how the run ended ---------------

inline constexpr Object kSummary{"/summary", ""};
inline constexpr Object kSummaryChannel{"/summary/channel", ""};
inline constexpr Object kSummaryUnit{"/summary/unit", ""};
inline constexpr Object kSummaryMin{"/summary/min", "channel"};
inline constexpr Object kSummaryMax{"/summary/max", "channel"};
inline constexpr Object kSummaryMean{"/summary/mean", "channel"};
inline constexpr Object kSummaryStd{"/summary/std", "channel"};
inline constexpr Object kSummaryPeak{"/summary/peak", "channel"};
inline constexpr Object kSummaryTMin{"/summary/t_min", "s"};
inline constexpr Object kSummaryTMax{"/summary/t_max", "s"};
inline constexpr Object kSummaryCount{"/summary/count", "count"};
inline constexpr Object kTermination{"/summary/termination", ""};
inline constexpr Object kReason{"/summary/reason", ""};
inline constexpr Object kTEnd{"/summary/t_end", "s"};
inline constexpr Object kSteps{"/summary/steps", "count"};  // accepted, rejected, rhs evaluations

// ---- /events ------------------------------------------------------------------------------------

inline constexpr Object kEvents{"/events", ""};
inline constexpr Attr kEventCount{"/events", "count", "count"};
inline constexpr Object kEventName{"/events/name", ""};
inline constexpr Object kEventT{"/events/t", "s"};
inline constexpr Object kEventDetail{"/events/detail", ""};

// ---- /limits: the campaign's limits, per matched channel
// -----------------------------------------

inline constexpr Object kLimits{"/limits", ""};
inline constexpr Attr kLimitCount{"/limits", "count", "count"};
inline constexpr Object kLimitChannel{"/limits/channel", ""};
inline constexpr Object kLimitMin{"/limits/min", "channel"};
inline constexpr Object kLimitMax{"/limits/max", "channel"};
inline constexpr Object kLimitValueMin{"/limits/value_min", "channel"};
inline constexpr Object kLimitValueMax{"/limits/value_max", "channel"};
inline constexpr Object kLimitExceeded{"/limits/exceeded", "0/1"};

// ---- /turning_points/<channel>: lossless turning points after the ramp-in, for rainflow
// -----------

inline constexpr Object kTurningPoints{"/turning_points", ""};
inline constexpr Attr kTpGate{"/turning_points", "gate", "channel"};
inline constexpr Attr kTpSamples{"/turning_points", "samples", "count"};
inline constexpr Attr kTpFromT{"/turning_points", "from_t_s", "s"};
// A record ended by its convergence (campaign.record_length): where the counted record ends
// (the integration's /summary/t_end may lie a step past it). Absent: it ends at t_end.
inline constexpr Attr kTpToT{"/turning_points", "to_t_s", "s"};
inline std::string turning_points(std::string_view channel) {
  return std::string(kTurningPoints.path) + "/" + std::string(channel);
}
// Attributes of /turning_points/<channel> (and of /timeseries/<channel>).
inline constexpr const char* kUnitAttr = "unit";        // the channel's unit (text)
inline constexpr const char* kDerivedAttr = "derived";  // derived channels: "a * x + b * y + c"
inline constexpr const char* kGateAttr = "gate";  // derived channels: their gate (channel unit)

// ---- /record_length: how a converged record length ended the record (absent for fixed)
// ---------

inline constexpr Object kRecordLength{"/record_length", ""};
inline constexpr Attr kRlMode{"/record_length", "mode", ""};               // "converged"
inline constexpr Attr kRlRecordS{"/record_length", "record_s", "s"};       // counted record length
inline constexpr Attr kRlMaxS{"/record_length", "max_s", "s"};             // the case's duration_s
inline constexpr Attr kRlConverged{"/record_length", "converged", "0/1"};  // 0: ran to max_s
inline constexpr Attr kRlBlocks{"/record_length", "blocks", "count"};
inline constexpr Attr kRlBlockS{"/record_length", "block_s", "s"};
inline constexpr Attr kRlWorst{"/record_length", "worst_relative_half_width", "1"};
inline constexpr Attr kRlWorstChannel{"/record_length", "worst_channel", ""};
// Per judged block boundary (not in the content digest: how the record was judged, not results
// beyond the attributes above): its record time and the widest relative half-width there.
inline constexpr Object kRlJudgedAt{"/record_length/judged_at_s", "s"};
inline constexpr Object kRlHistory{"/record_length/relative_half_width", "1"};

// ---- /timeseries: the selected channels' records (or the windows around their peaks)
// -------------

inline constexpr Object kTimeseries{"/timeseries", ""};
inline constexpr Attr kPeakWindow{"/timeseries", "peak_window_s", "s"};
inline std::string timeseries_window_attr(std::size_t w) {
  return "window_" + std::to_string(w);
}  // text
inline constexpr Object kTimeseriesTime{"/timeseries/time_s", "s"};
inline constexpr Object kTimeseriesWindow{"/timeseries/window", "index"};  // which peak's window
inline std::string timeseries(std::string_view channel) {
  return std::string(kTimeseries.path) + "/" + std::string(channel);
}

// ---- /run: facts of the run that wrote it (differ between runs; not results)
// ----------------------

inline constexpr Object kRun{"/run", ""};
inline constexpr Attr kWallS{"/run", "wall_s", "s"};
inline constexpr Attr kHost{"/run", "host", ""};
inline constexpr Attr kPid{"/run", "pid", ""};
inline constexpr Attr kDicampVersion{"/run", "dicamp_version", ""};
inline constexpr Attr kGitCommit{"/run", "git_commit", ""};
inline constexpr Attr kModelRevision{"/run", "model_revision", ""};
inline constexpr Attr kCampaignConfigHash{"/run", "campaign_config_hash", ""};

// ---- /case: the case as data (what post needs of it, without reading the TOML in /inputs) -------

inline constexpr Object kCase{"/case", ""};
inline constexpr Attr kCaseIdentity{"/case", "id", ""};
inline constexpr Attr kCaseWaveSeed{"/case", "wave_seed", "1"};
inline constexpr Attr kCaseWeight{"/case", "weight", "1"};  // as planned by the run
inline constexpr Attr kCaseExposure{"/case", "exposure_s_per_cycle", "s/cycle"};
inline constexpr Attr kCasePhases{"/case", "phases", ""};
// The operating point: sea state name (or "Hs 2.50 m" for a case given hs_m, "-" without a
// seaway), heading and ship speed (0 where the case's motion has none).
inline constexpr Attr kCaseSeaState{"/case", "sea_state", ""};
inline constexpr Attr kCaseHeading{"/case", "heading_deg", "deg"};
inline constexpr Attr kCaseSpeed{"/case", "speed_kn", "kn"};
// The case's true wind as the solver used it: speed and the direction it blows from, relative
// to the bow (+ from starboard; the [wind] offset added to the waves' heading). Post's
// wind-over-deck envelopes form the relative wind from these and speed_kn. Absent in results
// written before them.
inline constexpr Attr kCaseTrueWindSpeed{"/case", "true_wind_speed_kn", "kn"};
inline constexpr Attr kCaseTrueWindFrom{"/case", "true_wind_from_deg", "deg"};
// The factor levels, one entry per campaign axis in the campaign's order ("-": the axis does
// not apply); absent when the campaign has no axes.
inline constexpr Object kCaseAxis{"/case/axis", ""};
inline constexpr Object kCaseLevel{"/case/level", ""};
// The resolved case (its canonical dump, campaign/config/parameter_log.hpp): one attribute per
// parameter its reader read, defaults included, named by its dotted key ("motion.heading_deg",
// "aircraft_file.station[1].x_m"): integers int64, numbers float64, booleans int64 0/1, strings
// text, arrays text ("[1, 2, 3]"), read files their content checksum.
inline constexpr Object kCaseParameters{"/case/parameters", ""};

// One resolved parameter of a case.
struct CaseParameter {
  enum Kind { integer, number, text } kind = text;
  std::string key;
  std::int64_t integer_value = 0;
  double number_value = 0.0;
  std::string text_value;
};

// The /case group as a struct: written by the run, read by post.
struct ResultCase {
  std::string id;
  std::uint64_t wave_seed = 0;
  double weight = 0.0, exposure_s_per_cycle = 0.0;
  std::string phases;
  std::vector<std::pair<std::string, std::string>> levels;  // (axis, level), campaign order
  std::string sea_state = "-";
  double heading_deg = 0.0, speed_kn = 0.0;
  std::optional<double> true_wind_speed_kn, true_wind_from_deg;  // both or neither
  std::vector<CaseParameter> parameters;  // written; read_result_case leaves it empty

  // "axis=level,axis=level" (the root attribute `levels`, and post's tables).
  std::string levels_text() const;
};

// Writes /case (not covered by the content digest: attributes and the case as planned).
void write_result_case(H5Writer& h5, const ResultCase& c);
// Reads /case but its parameters; RunError naming the file when it has none (a result of a
// dicamp before /case: run the campaign again).
ResultCase read_result_case(const H5Reader& h5);

// The groups whose datasets the content digest covers (not attributes, not /case).
inline constexpr const char* kDigestGroups[] = {
    kInputs.path, kSummary.path, kEvents.path, kLimits.path, kTurningPoints.path, kTimeseries.path};

}  // namespace dicamp::campaign::result_schema
