// One description per parameter (README "Configuration reference"): each parameter struct has,
// next to it, a `describe(V&, Struct&)` that names every field once, with
//   - the key a file or a flag spells it with, its unit as suffix ("stroke_max_m", "speed_kn"),
//   - whether it is required, else its default (the struct's initialiser),
//   - its rule (a numeric range) and a one-line doc,
// and every consumer is a visitor over that one description: the TOML reader (strict keys,
// file:line of the offending key), the CLI flags, the generated docs/config-reference.md, and
// the tests that walk every parameter (tests/unit/test_param_descriptions.cpp). A rule changed
// here changes all of them; they cannot disagree.
//
// A visitor V provides
//   v.number(const Param&, double&)           a real number, SI inside, key units outside
//   v.integer(const Param&, Int&)             an integer (int, std::int64_t, std::uint64_t)
//   v.choice(const Param&, E&, names)         one of a NameTable's spellings
//   v.flag(const Param&, bool&)
//   v.numbers(const Param&, std::span<double>) a fixed-size array ("[x, y, z]"), the rule and
//                                             the unit on each element
//   v.name(const Param&, std::string&)        a string that becomes a name (a station, a
//                                             channel: core/name_table's characters)
//   v.text(const Param&, std::string&)        any other string (a reference to a named thing
//                                             of another file, a channel pattern)
//   v.when(bool active, std::string_view condition, F describe_more)
//                                             fields that apply only under `condition`
//                                             ("spring = \"gas\""): readers enter when active,
//                                             the reference generator always (and says so).
// Keys live in the one table the visitor is positioned on; tables are the readers' business.
//
// Kept free of I/O and of toml++ (STYLE.md 1: core is Eigen only), like Drake's
// DRAKE_NVP serialize() member: one function names the fields, archives decide what to do.
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/types.hpp"
#include "core/validation.hpp"

namespace dicamp::core {

// A numeric bound on the value as written (key units). Empty = any finite value. Designated
// initialisers work: Rule{.min = 0, .max = 360, .max_exclusive = true} -> "must be in [0, 360)".
struct Rule {
  std::optional<double> min{}, max{};
  bool min_exclusive = false, max_exclusive = false;

  static Rule positive() { return {.min = 0.0, .min_exclusive = true}; }      // "must be > 0"
  static Rule non_negative() { return {.min = 0.0}; }                         // "must be >= 0"
  static Rule range(double lo, double hi) { return {.min = lo, .max = hi}; }  // "[lo, hi]"
  // (lo, hi]: "must be in (lo, hi]".
  static Rule range_above(double lo, double hi) {
    return {.min = lo, .max = hi, .min_exclusive = true};
  }

  bool allows(double v) const;
  bool bounded() const { return min || max; }
  std::string describe() const;  // "must be > 0", "must be in [0, 1]", "" when unbounded
  // A value the rule refuses, for the generated bad-input tests: just past a bound.
  std::optional<double> outside_value() const;
};

// How a key's unit maps to SI inside. Conversions go through core/types.hpp's functions so a
// value read through a description is bit-identical to one converted by hand.
enum class KeyUnit { si, deg, kn };

inline double to_si(KeyUnit u, double v) {
  switch (u) {
    case KeyUnit::deg:
      return deg2rad(v);
    case KeyUnit::kn:
      return knots2ms(v);
    case KeyUnit::si:
      break;
  }
  return v;
}
inline double from_si(KeyUnit u, double v) {
  switch (u) {
    case KeyUnit::deg:
      return rad2deg(v);
    case KeyUnit::kn:
      return ms2knots(v);
    case KeyUnit::si:
      break;
  }
  return v;
}

inline constexpr bool kRequired = true;

// A point's three coordinates as the span v.numbers() takes.
inline std::span<double> coordinates(Vec3& v) { return {v.data(), 3}; }

struct Param {
  std::string_view key;   // as written, unit suffix included
  std::string_view doc;   // one line: what it is and why it matters
  Rule rule{};            // on the value as written
  bool required = false;  // else the struct's initialiser is the default
  KeyUnit unit = KeyUnit::si;
  // A default that depends on other inputs ("the aircraft file's mass_kg"): the reader sets
  // the field to it before reading, the reference prints this text instead of the initialiser.
  std::string_view default_doc{};
};

// A rule that involves several fields, named at the one field the user must change (so a
// reader reports it at that key's line): "transition_m = 0.2: must be < stroke_max_m / 2".
struct FieldProblem {
  std::string_view key;
  double value = 0.0;  // as written
  std::string rule;
  std::string message() const { return field_message(key, value, rule); }
};

// "must be > 0" etc. for a value as written, or nullopt when the rule holds (NaN and
// infinities always break it).
std::optional<std::string> rule_problem(const Rule& rule, double value);

// The visitor behind validate(): the first described value that breaks its rule, as
// "key = value: must be ...", for callers that build a struct in code rather than read a file
// (a reader reports the same rule at the key's line first).
class RuleCheck {
 public:
  std::optional<std::string> problem;

  void number(const Param& p, const double& x) { check(p, from_si(p.unit, x)); }
  template <class Int>
  void integer(const Param& p, const Int& x) {
    check(p, static_cast<double>(x));
  }
  void flag(const Param&, const bool&) {}
  void numbers(const Param& p, std::span<double> x) {
    for (const double v : x) check(p, from_si(p.unit, v));
  }
  void name(const Param&, const std::string&) {}
  void text(const Param&, const std::string&) {}
  template <class E, class Names>
  void choice(const Param&, const E&, const Names&) {}
  template <class F>
  void when(bool active, std::string_view, F&& more) {
    if (active) more();
  }

 private:
  void check(const Param& p, double v);
};

template <class S>
std::optional<std::string> check_rules(S s) {  // by value: describe() takes a mutable struct
  RuleCheck c;
  describe(c, s);
  return c.problem;
}

}  // namespace dicamp::core
