// The planner behind plan_campaign (campaign_plan.hpp): reads a campaign file into phases and
// axes (plan_read.cpp, plan_axes.cpp), expands their combinations into resolved cases
// (plan_expand.cpp), reading each through the case reader over the template and files parsed
// once, with its levels' values where the reader reads their keys (toml_overlay.hpp; its id is
// the parameters read), a template value's errors mapped to the campaign file's lines
// (plan_validate.cpp). Internal to campaign/plan.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "campaign/config/key_error.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/plan/campaign_params.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/plan/plan_overrides.hpp"

namespace dicamp::campaign::plan_detail {

// Factor combinations of one campaign (phases x levels): 100x the reference study's 10,738. A
// few dozen two-level axes multiply to billions, which planning would not finish.
inline constexpr std::size_t kMaxCombinations = 1'000'000;

struct Level {
  std::string name;
  double p = 1.0;
  std::vector<Override> overrides;
};

struct Condition {
  int axis = -1;  // -1: phase
  std::vector<int> levels;
};

struct Axis {
  std::string name;
  int line = 0;
  std::vector<Level> levels;
  std::vector<Condition> when;
  std::string when_text;
};

struct Phase {
  std::string name;
  double time_s = 0.0;
  std::vector<Override> overrides;
};

bool holds(const Condition& c, const std::vector<int>& chosen, std::size_t phase);

// One combination's values over the template and the aircraft and ship files (its phase's and
// levels' overrides, toml_overlay.hpp): what the case reader reads over the files as parsed
// once; each target's origin by the key the case reader names (Override::key_text).
struct CaseOverlays {
  std::shared_ptr<TomlOverlay> cas, air, ship;  // air, ship: null where no override sets them
  std::map<std::string, Origin> origins;
  std::vector<const Override*> applied;
};
// InputError where two of the combination's overrides set the same key (campaign file
// `file`).
CaseOverlays overlays_of(const std::string& file, const std::vector<Phase>& phases,
                         const std::vector<Axis>& axes, const std::vector<int>& chosen,
                         std::size_t phase);

// What a plan keeps to read its cases again (read_planned_case): the campaign file as parsed,
// its template, and its phases' and levels' overrides (their values are nodes of `raw`).
struct PlanSource {
  std::shared_ptr<const toml::table> raw;
  const toml::table* template_table = nullptr;
  std::string path;  // the campaign file as given (its messages)
  std::vector<Phase> phases;
  std::vector<Axis> axes;
};

// One combination's files as text, for the record a case's results carry (/case/toml and the
// resolved aircraft and ship files): the template and, where a level or phase overrides them,
// the base aircraft and ship files, with the overrides applied.
struct Combination {
  toml::table cas;
  std::optional<toml::table> air, ship;
};

class Planner {
 public:
  Planner(const std::string& path, const PlanOptions& options) : path_(path), options_(options) {}

  CampaignPlan run();

 private:
  // plan_read.cpp
  void read_header(const TomlTableReader& root);
  void read_limits(const TomlTableReader& c);
  void read_derived(const TomlTableReader& c);
  void read_template(const TomlTableReader& root);
  void load_base_file(const char* key, toml::table& out, std::string& file, std::string& hash);
  void read_phases(const TomlTableReader& root);
  std::vector<Override> read_overrides(const toml::table* level_raw, const std::string& display,
                                       int line);
  Origin template_origin(const std::string& key) const;
  // plan_axes.cpp
  void read_axes(const TomlTableReader& root);
  Axis read_axis(const TomlTableReader& t, const toml::table& rt);
  void read_value_levels(const TomlTableReader& t, const toml::table& rt, const AxisKeys& keys,
                         Axis& ax);
  std::vector<double> fold_probabilities(const TomlTableReader& t, const toml::array& vals);
  void read_table_levels(const TomlTableReader& t, const toml::table& rt, const std::string& key,
                         const std::vector<TomlTableReader>& level_tables, Axis& ax);
  void read_when(const TomlTableReader& t, const toml::table& rt, Axis& ax);
  Condition read_condition(const std::string& ref, const toml::node& node, const Origin& o,
                           std::vector<std::string>& names) const;
  // plan_expand.cpp
  double summarise_phases_and_axes();
  void check_combination_count() const;
  void expand(std::size_t axis, std::vector<int>& chosen, double p, std::size_t phase);
  bool count(std::size_t axis, std::vector<int>& chosen, std::size_t phase, std::size_t& n) const;
  void resolve(const std::vector<int>& chosen, double p, std::size_t phase);
  bool first_of_a_level(const std::vector<int>& chosen, std::size_t phase);
  Combination combine(const std::vector<int>& chosen, std::size_t phase) const;
  bool merge_into_known(const std::string& id_hex, double weight, const std::string& phase_name);
  void record_texts(const std::vector<int>& chosen, std::size_t phase, PlannedCase& pc);
  // plan_validate.cpp
  // Reads a combination's case (its values into `log` if given); InputError at the campaign
  // file's line and key that set the bad value.
  void read_combination(const CaseOverlays& k, ParameterLog* log = nullptr);
  void check_derived_channels(const CaseSpec& spec);
  void read_record_length(const TomlTableReader& c);
  // The campaign file's error for the reader's error `e` at a value of the template.
  KeyError template_error(const KeyError& e) const;
  void validate_template_values(const CaseOverlays& first);
  void check_overrides() const;

  std::string path_;
  PlanOptions options_;
  CampaignPlan plan_;
  std::shared_ptr<toml::table> raw_;
  const toml::table* template_ = nullptr;
  int template_line_ = 1;
  toml::table base_aircraft_, base_ship_;
  std::string aircraft_file_, ship_file_;
  std::string base_aircraft_hash_, base_ship_hash_;
  std::vector<Phase> phases_;
  std::vector<Axis> axes_;
  std::unordered_map<std::string, std::size_t> by_id_;
  std::unordered_map<std::string, int> file_index_;
  CaseFileCache file_cache_;
  bool covering_pass_ = false;
  std::vector<std::vector<bool>> level_read_;
  std::vector<bool> phase_read_;
  bool derived_checked_ = false;
  bool template_checked_ = false;
};

}  // namespace dicamp::campaign::plan_detail
