// Described parameters (core/param.hpp) as command-line flags: the same key, rule and default
// as in a file, spelled --key-with-dashes ("heading_deg" -> --heading-deg). FlagOptions adds
// one option per parameter to a Boost.Program_options description (default and rule in its
// help); FlagValues applies the given ones to a struct, refusing a value outside its rule with
// exit 2: "--heading-deg 400: must be in [-360, 360]".
#pragma once

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/config/param_reference.hpp"
#include "core/error.hpp"
#include "core/name_table.hpp"
#include "core/param.hpp"
#include "core/validation.hpp"

namespace dicamp::campaign {

// "x,y,z" as numbers, or exit 2 naming the flag and the item: "--point 1,a: 'a' is not a number".
inline std::vector<double> parse_number_list(const std::string& flag, const std::string& text,
                                             char sep) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError("--" + flag + " " + text + ": '" + item + "' is not a number");
    out.push_back(v);
  }
  return out;
}

// "heading-deg" (without the dashes Program_options adds).
inline std::string flag_name(const core::Param& p) { return option_of_key(p.key); }

inline std::string flag_help(const core::Param& p, const std::string& default_text) {
  std::string h(p.doc);
  const std::string unit = unit_of_key(std::string(p.key));
  if (!unit.empty()) h += " (" + unit + ")";
  h += "; default " + default_text;
  if (p.rule.bounded()) h += ", " + p.rule.describe();
  return h;
}

class FlagOptions {
 public:
  explicit FlagOptions(boost::program_options::options_description& opts) : opts_(opts) {}

  void number(const core::Param& p, double& x) {
    add(p, boost::program_options::value<double>(), core::number_text(core::from_si(p.unit, x)));
  }
  template <class Int>
  void integer(const core::Param& p, Int& x) {
    add(p, boost::program_options::value<std::int64_t>(), std::to_string(x));
  }
  void flag(const core::Param& p, bool& x) {
    add(p, boost::program_options::value<bool>(), x ? "true" : "false");
  }
  void numbers(const core::Param& p, std::span<double> x) {
    std::string d;
    for (std::size_t i = 0; i < x.size(); ++i)
      d += (i ? "," : "") + core::number_text(core::from_si(p.unit, x[i]));
    add(p, boost::program_options::value<std::string>(), d);
  }
  void name(const core::Param& p, std::string& x) {
    add(p, boost::program_options::value<std::string>(), x);
  }
  void text(const core::Param& p, std::string& x) {
    add(p, boost::program_options::value<std::string>(), x);
  }
  template <class E, std::size_t K>
  void choice(const core::Param& p, E& x, const core::NameTable<E, K>& names) {
    add(p, boost::program_options::value<std::string>(),
        std::string(core::name_of(names, x)) + " (" + core::joined_names(names) + ")");
  }
  template <class F>
  void when(bool, std::string_view, F&& more) {
    more();
  }

 private:
  void add(const core::Param& p, const boost::program_options::value_semantic* v,
           const std::string& default_text) {
    const std::string name = flag_name(p);
    // A default that depends on other inputs ("the case file's duration_s") is said as such.
    const std::string shown = p.default_doc.empty() ? default_text : std::string(p.default_doc);
    opts_.add_options()(name.c_str(), v, flag_help(p, shown).c_str());
  }
  boost::program_options::options_description& opts_;
};

class FlagValues {
 public:
  explicit FlagValues(const boost::program_options::variables_map& vm) : vm_(vm) {}

  void number(const core::Param& p, double& x) const {
    const std::string f = flag_name(p);
    if (!vm_.count(f)) return;
    const double v = vm_[f].as<double>();
    check(p, f, v);
    x = core::to_si(p.unit, v);
  }
  template <class Int>
  void integer(const core::Param& p, Int& x) const {
    const std::string f = flag_name(p);
    if (!vm_.count(f)) return;
    const std::int64_t v = vm_[f].as<std::int64_t>();
    check(p, f, static_cast<double>(v));
    x = static_cast<Int>(v);
  }
  void flag(const core::Param& p, bool& x) const {
    const std::string f = flag_name(p);
    if (vm_.count(f)) x = vm_[f].as<bool>();
  }
  // "--tip-m 1.2,0,0.5": comma-separated, as many as the parameter has.
  void numbers(const core::Param& p, std::span<double> x) const {
    const std::string f = flag_name(p);
    if (!vm_.count(f)) return;
    const std::string v = vm_[f].as<std::string>();
    const std::vector<double> d = parse_number_list(f, v, ',');
    if (d.size() != x.size())
      throw InputError("--" + f + " " + v + ": expected " + std::to_string(x.size()) +
                       " comma-separated numbers");
    for (std::size_t i = 0; i < x.size(); ++i) {
      check(p, f, d[i]);
      x[i] = core::to_si(p.unit, d[i]);
    }
  }
  void name(const core::Param& p, std::string& x) const { text(p, x); }
  void text(const core::Param& p, std::string& x) const {
    const std::string f = flag_name(p);
    if (vm_.count(f)) x = vm_[f].as<std::string>();
  }
  template <class E, std::size_t K>
  void choice(const core::Param& p, E& x, const core::NameTable<E, K>& names) const {
    const std::string f = flag_name(p);
    if (!vm_.count(f)) return;
    const std::string v = vm_[f].as<std::string>();
    const auto e = core::find_by_name(names, v);
    if (!e)
      throw InputError("--" + f + " " + v + ": unknown value (valid values are " +
                       core::joined_names(names) + ")");
    x = *e;
  }
  template <class F>
  void when(bool active, std::string_view, F&& more) const {
    if (active) more();
  }

 private:
  static void check(const core::Param& p, const std::string& f, double v) {
    if (auto e = core::rule_problem(p.rule, v))
      throw InputError("--" + f + " " + core::number_text(v) + ": " + *e);
  }
  const boost::program_options::variables_map& vm_;
};

// A rule over several flags' values (core's relation_problem), named at the flag to change:
// "--omega-min-rad-s 2: must be < omega_max_rad_s = 1".
[[noreturn]] inline void fail_relation(const core::FieldProblem& f) {
  throw InputError("--" + option_of_key(f.key) + " " + core::number_text(f.value) + ": " + f.rule);
}

}  // namespace dicamp::campaign
