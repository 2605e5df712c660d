// The parameter descriptions (core/param.hpp) walked whole: every described parameter says its
// unit (by its key's suffix, or it is dimensionless by name), whether it is required or its
// default, its rule and what it is; the committed configuration reference is the one the
// descriptions generate; and validate() of the core structs applies the same rules the files
// do (the polytropic exponent was [1, 1.67] in the reader and [1, 1.4] in validate()).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "campaign/config/param_reference.hpp"
#include "core/oleo.hpp"
#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/simulation.hpp"
#include "core/tire.hpp"
#include "tests/support/sample_oleo.hpp"

namespace dicamp::campaign {
namespace {

// Numeric keys that are dimensionless by name (a ratio, an exponent, a count, a seed, a shape
// factor); every other number must carry its unit as suffix (choices and flags have none).
const std::set<std::string> kDimensionless{"tire_servicing",  // factors and coefficients
                                           "oleo_servicing",
                                           "mu_static",
                                           "mu_dynamic",
                                           "exponent",
                                           "rolling_resistance",
                                           "gamma",
                                           "sigma_a",
                                           "sigma_b",
                                           "spreading_s",
                                           "components",
                                           "rel_tol",
                                           "max_steps",
                                           "seed",
                                           "thrust_fraction",
                                           "axis",  // a direction, normalised
                                           "max_force_fraction",
                                           "cd_frontal",
                                           "cd_side",
                                           "cd_plan",
                                           "wheels",
                                           "limits_rays"};  // a count of rays
// The post and campaign files': counts (of bins, cases, speeds, cycles), S-N slopes, strength
// factors and the record length's fractions (tolerance, confidence).
const std::set<std::string> kPostDimensionless{"n",
                                               "worst_cases",
                                               "speed_count",
                                               "wind_speed_count",
                                               "cycles",
                                               "cutoff_cycles",
                                               "reference_cycles",
                                               "life_reduction_below_cycles",
                                               "cycles_per_year",
                                               "design_life_cycles",
                                               "slope",
                                               "slopes",
                                               "knee_cycles",
                                               "surface",
                                               "size",
                                               "impact",
                                               "reliability",
                                               "temperature",
                                               "corrosion",
                                               "flaw",
                                               "life_reduction",
                                               "tolerance",
                                               "confidence",
                                               "sn_slope",
                                               "p"};  // an axis level's probability
// A ratio, a coefficient or an exponent is dimensionless by its name's last word.
bool dimensionless_by_name(const std::string& key) {
  for (const char* word : {"_ratio", "_coefficient", "_coeff", "_exponent"})
    if (key.ends_with(word)) return true;
  return false;
}
// [deck.positions]' keys are the positions' names (dla, traverse...): metres, as their doc
// lines say.
const std::set<std::string> kPositionNames{"dla", "traverse", "hangar", "launch", "recovery"};
// Keys whose unit depends on another key, stated in their doc line instead.
const std::set<std::string> kUnitInDoc{
    "coefficient",  // N / (m/s)^exponent
    "abs_tol",      // of each state in its own unit (m, rad, m/s, ...)
    "lo",           // a post file's bin edges: in the channel's unit
    "hi",
    "pa_per_unit",   // Pa per the channel's unit
    "allowable",     // an envelope's: in its channel's unit
    "fatigue_gate",  // a campaign's: in each fatigue channel's unit
    "min",           // a campaign limit's: in each channel's unit
    "max",
    "offset",  // a derived channel's: in its unit; its terms' factors per channel unit
    "gate",         "terms",
};

TEST(ParamDescriptions, EveryParameterHasItsUnitDefaultRuleAndDoc) {
  auto rows = described_parameters();
  const auto flags = described_flags();  // the flags over a case file, alike
  EXPECT_GE(flags.size(), 11u);
  rows.insert(rows.end(), flags.begin(), flags.end());
  ASSERT_GT(rows.size(), 50u);
  std::set<std::string> seen;
  for (const ParamRow& r : rows) {
    const std::string where = r.file + " " + r.table + " " + r.key;
    EXPECT_FALSE(r.key.empty()) << where;
    // (A key may mean one thing under one condition and another under another: an S-N
    // curve's stress_pa is a number for form = "basquin" and an array for form = "table".)
    EXPECT_TRUE(seen.insert(r.table + "/" + r.condition + "/" + r.key).second)
        << where << ": described twice";
    const bool unit_named = !unit_of_key(r.key).empty();
    const bool unitless_kind = r.kind == ParamKind::choice || r.kind == ParamKind::flag ||
                               r.kind == ParamKind::name || r.kind == ParamKind::text ||
                               r.kind == ParamKind::texts || r.kind == ParamKind::nested;
    EXPECT_TRUE(unit_named || unitless_kind || dimensionless_by_name(r.key) ||
                kDimensionless.count(r.key) || kPostDimensionless.count(r.key) ||
                kUnitInDoc.count(r.key) ||
                (r.table == "[deck.positions]" && kPositionNames.count(r.key)))
        << where << ": no unit suffix and not dimensionless by name";
    EXPECT_FALSE(unit_named && (kDimensionless.count(r.key) || kPostDimensionless.count(r.key)))
        << where << ": listed dimensionless";
    EXPECT_TRUE(r.required || !r.default_text.empty())
        << where << ": neither required nor a default";
    if (r.kind == ParamKind::number || r.kind == ParamKind::integer ||
        r.kind == ParamKind::numbers || r.kind == ParamKind::number_list ||
        r.kind == ParamKind::number_table) {
      EXPECT_TRUE(r.rule.bounded()) << where << ": a number without a range";
    }
    if (r.kind == ParamKind::nested) {
      EXPECT_FALSE(r.shape.empty()) << where << ": what it holds";
    }
    if (r.kind == ParamKind::choice) {
      EXPECT_FALSE(r.choices.empty()) << where;
    }
    EXPECT_GT(r.doc.size(), 8u) << where << ": no doc line";
    EXPECT_EQ(r.doc.find('\n'), std::string::npos) << where << ": doc is one line";
    EXPECT_FALSE(r.override_key.empty()) << where;
  }
}

// A default must satisfy its own rule (a default outside it could never be written in a file).
TEST(ParamDescriptions, EveryDefaultSatisfiesItsRule) {
  for (const ParamRow& r : described_parameters()) {
    if (r.required || r.default_from_context ||
        (r.kind != ParamKind::number && r.kind != ParamKind::integer))
      continue;
    const double v = std::stod(r.default_text);
    EXPECT_TRUE(r.rule.allows(v)) << r.table << " " << r.key << " = " << r.default_text << ": "
                                  << r.rule.describe();
  }
}

TEST(ParamDescriptions, UnitsComeFromTheKeySuffix) {
  EXPECT_EQ(unit_of_key("stroke_max_m"), "m");
  EXPECT_EQ(unit_of_key("vertical_damping_n_s_m"), "N s/m");
  EXPECT_EQ(unit_of_key("k2_n_m2"), "N/m^2");
  EXPECT_EQ(unit_of_key("v_start_m_s"), "m/s");
  EXPECT_EQ(unit_of_key("friction_decay_s_m"), "s/m");
  EXPECT_EQ(unit_of_key("omega_max_rad_s"), "rad/s");
  EXPECT_EQ(unit_of_key("heading_deg"), "deg");
  EXPECT_EQ(unit_of_key("speed_kn"), "kn");
  EXPECT_EQ(unit_of_key("spreading_s"), "");  // the cos-2s exponent, not seconds
  EXPECT_EQ(unit_of_key("gamma"), "");
  EXPECT_EQ(unit_of_key("roll_quadratic_damping_nms2"), "N m s^2");
  EXPECT_EQ(flag_of_key("omega_max_rad_s"), "--omega-max-rad-s");
}

TEST(ParamDescriptions, TheCommittedReferenceIsTheGeneratedOne) {
  const std::string path = std::string(DICAMP_SOURCE_DIR) + "/docs/config-reference.md";
  std::ifstream f(path);
  ASSERT_TRUE(f) << path;
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), config_reference_markdown())
      << path << " is stale: regenerate it with `build/release/dicamp config-reference > "
      << "docs/config-reference.md`";
}

// validate() reads the same descriptions: every described number of the strut set outside its
// rule is refused, naming that key, without a file.
// Sets the one field a row names, through the description itself (a visitor that writes).
struct Setter {
  const std::string& key;
  double value;
  void number(const core::Param& q, double& x) const {
    if (q.key == key) x = core::to_si(q.unit, value);  // the value as written, SI inside
  }
  template <class Int>
  void integer(const core::Param&, Int&) const {}
  void flag(const core::Param&, bool&) const {}
  void numbers(const core::Param&, std::span<double>) const {}
  void name(const core::Param&, std::string&) const {}
  void text(const core::Param&, std::string&) const {}
  template <class E, class N>
  void choice(const core::Param&, E&, const N&) const {}
  template <class F>
  void when(bool, std::string_view, F&& more) const {
    more();
  }
};

TEST(ParamDescriptions, ValidateAppliesTheDescribedRules) {
  const core::OleoParams good = test::sample_oleo();
  ASSERT_EQ(core::validate(good), std::nullopt);
  int checked = 0;
  for (const ParamRow& r : described_parameters()) {
    if (r.table != "[station.oleo]" || r.kind != ParamKind::number ||
        r.condition == "spring = \"linear\"")
      continue;
    core::OleoParams p = good;
    Setter set{r.key, *r.rule.outside_value()};
    describe(set, p);
    const auto e = core::validate(p);
    ASSERT_TRUE(e.has_value()) << r.key;
    EXPECT_EQ(e->rfind(r.key + " = ", 0), 0u) << *e;
    ++checked;
  }
  EXPECT_GE(checked, 12);
  core::OleoParams hot = good;
  hot.polytropic_exponent = 1.5;  // accepted by the reader before, refused by validate()
  EXPECT_EQ(core::validate(hot), "polytropic_exponent = 1.5: must be in [1, 1.4]");
  core::OleoParams linear = good;
  linear.spring_model = core::OleoSpringModel::linear;
  linear.linear_stiffness_n_m = 0.0;
  EXPECT_EQ(core::validate(linear), "linear_stiffness_n_m = 0: must be in (0, 1e+10]");
}

// The other way: every value a description allows, up to its bounds, is one validate() takes
// too (a rule over several fields may still refuse it: its message names the other field).
// Before: the hull's block_coefficient = 0.3, allowed by [hull]'s [0.3, 1], was refused by
// validate()'s (0.3, 1]; and [operation] mu_static = 3, allowed by (0, 3], by (0, 3) (at the
// [case] table's line).
template <class S, class Validate>
int expect_bounds_taken(const std::string& table, const S& good, Validate validate) {
  EXPECT_EQ(validate(good), std::nullopt) << table;
  int checked = 0;
  for (const ParamRow& r : described_parameters()) {
    if (r.table != table || r.kind != ParamKind::number || !r.condition.empty()) continue;
    std::vector<double> bounds;
    if (r.rule.min)
      bounds.push_back(r.rule.min_exclusive ? std::nextafter(*r.rule.min, 1e300) : *r.rule.min);
    if (r.rule.max)
      bounds.push_back(r.rule.max_exclusive ? std::nextafter(*r.rule.max, -1e300) : *r.rule.max);
    for (const double b : bounds) {
      S p = good;
      Setter set{r.key, b};
      describe(set, p);
      const std::optional<std::string> e = validate(p);
      const bool own_range = e && e->rfind(r.key + " = ", 0) == 0 &&
                             e->substr(e->find(": ")).find('_') == std::string::npos;
      EXPECT_FALSE(own_range) << table << " " << r.key << " = " << b << ": " << *e;
      ++checked;
    }
  }
  return checked;
}

TEST(ParamDescriptions, ValidateTakesEveryValueTheDescriptionsAllow) {
  int checked = 0;
  checked += expect_bounds_taken("[station.oleo]", test::sample_oleo(),
                                 [](const core::OleoParams& p) { return core::validate(p); });
  checked += expect_bounds_taken("[station.tire]", core::TireParams{},
                                 [](const core::TireParams& p) { return core::validate(p); });
  checked += expect_bounds_taken("[hull]", core::HullParams{},
                                 [](const core::HullParams& p) { return core::validate(p); });
  // [motion] of a seaway: its own keys and its spectrum's, each struct through its description.
  checked += expect_bounds_taken("[motion]", core::SeawayParams{},
                                 [](const core::SeawayParams& p) { return core::validate(p); });
  checked += expect_bounds_taken("[motion]", core::SpectrumParams{},
                                 [](const core::SpectrumParams& p) { return core::validate(p); });
  EXPECT_GE(checked, 60);
  core::DeckFriction f;
  f.mu_static = 3.0;  // [operation] mu_static: (0, 3]
  EXPECT_EQ(core::validate(f), std::nullopt);
}

}  // namespace
}  // namespace dicamp::campaign
