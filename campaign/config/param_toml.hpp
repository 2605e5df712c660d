// Reads described parameters (core/param.hpp) from one TOML table: the visitor that makes a
// description the file format. Every key is checked by the reader (strict keys, the rule of its
// description, file:line of the offending key); an absent optional key keeps the struct's
// initialiser, which is the documented default, and that default enters the document's
// parameter log (parameter_log.hpp) like a value read.
//
//   core::OleoParams o;
//   TomlParams in(table);
//   describe(in, o);      // every key of the [station.oleo] table the description names
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "campaign/config/toml_reader.hpp"
#include "core/name_table.hpp"
#include "core/param.hpp"

namespace dicamp::campaign {

class TomlParams {
 public:
  explicit TomlParams(const TomlTableReader& table) : t_(table) {}

  void number(const core::Param& p, double& x) const {
    if (p.required || t_.has(p.key))
      x = core::to_si(p.unit, t_.required_double(p.key, p.rule));
    else
      log_default(p, {LoggedValue::number, 0, core::from_si(p.unit, x), {}});
  }
  template <class Int>
  requires std::is_integral_v<Int>
  void integer(const core::Param& p, Int& x) const {
    if (p.required || t_.has(p.key))
      x = static_cast<Int>(t_.required_int64(p.key, p.rule));
    else
      log_default(p, {LoggedValue::integer, static_cast<std::int64_t>(x), 0.0, {}});
  }
  void flag(const core::Param& p, bool& x) const {
    if (p.required || t_.has(p.key))
      x = t_.required_bool(p.key);
    else
      log_default(p, {LoggedValue::integer, x ? 1 : 0, 0.0, {}});
  }
  void numbers(const core::Param& p, std::span<double> x) const {
    if (!p.required && !t_.has(p.key)) {
      if (t_.log_target().log) {
        std::vector<double> as_written(x.begin(), x.end());
        for (double& v : as_written) v = core::from_si(p.unit, v);
        log_default(p, {LoggedValue::literal, 0, 0.0, number_list_text(as_written)});
      }
      return;
    }
    const auto v = t_.double_array(p.key, x.size(), p.rule);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = core::to_si(p.unit, v[i]);
  }
  // An array of any length (the rule and the unit on each element); the empty array too.
  void number_list(const core::Param& p, std::vector<double>& x) const {
    if (!p.required && !t_.has(p.key)) {
      if (t_.log_target().log) {
        std::vector<double> as_written(x);
        for (double& v : as_written) v = core::from_si(p.unit, v);
        log_default(p, {LoggedValue::literal, 0, 0.0, number_list_text(as_written)});
      }
      return;
    }
    x = t_.double_array(p.key, 0, p.rule);
    for (double& v : x) v = core::to_si(p.unit, v);
  }
  void name(const core::Param& p, std::string& x) const {
    if (p.required || t_.has(p.key))
      x = t_.required_name(p.key);
    else
      log_default(p, {LoggedValue::string, 0, 0.0, x});
  }
  void text(const core::Param& p, std::string& x) const {
    if (p.required || t_.has(p.key))
      x = t_.required_string(p.key);
    else
      log_default(p, {LoggedValue::string, 0, 0.0, x});
  }
  // Optional keys with no default (campaign/config/case_motion_params.hpp): an absent key
  // leaves the value empty and enters no parameter log.
  void number(const core::Param& p, std::optional<double>& x) const {
    if (p.required || t_.has(p.key)) x = core::to_si(p.unit, t_.required_double(p.key, p.rule));
  }
  template <std::size_t N>
  void numbers(const core::Param& p, std::optional<std::array<double, N>>& x) const {
    if (!p.required && !t_.has(p.key)) return;
    const auto v = t_.double_array(p.key, N, p.rule);
    x.emplace();
    for (std::size_t i = 0; i < N; ++i) (*x)[i] = core::to_si(p.unit, v[i]);
  }
  void text(const core::Param& p, std::optional<std::string>& x) const {
    if (p.required || t_.has(p.key)) x = t_.required_string(p.key);
  }
  void texts(const core::Param& p, std::optional<std::vector<std::string>>& x) const {
    if (!t_.has(p.key)) {
      if (p.required) t_.fail(p.key, "missing required key");
      return;
    }
    x = t_.string_array(p.key);
  }
  // A file the case reads: it must exist, and the log holds its content (existing_file).
  void file(const core::Param& p, std::string& x) const {
    if (p.required || t_.has(p.key)) x = t_.existing_file(p.key);
  }
  // A table whose keys are data, each a number under the rule ("terms = { \"probe.radial\" =
  // 2.0e3 }"), in file order.
  void number_table(const core::Param& p, std::vector<std::pair<std::string, double>>& x) const {
    if (!p.required && !t_.has(p.key)) return;
    const TomlTableReader sub = t_.required_table(p.key);
    x.clear();
    for (const std::string& k : sub.keys())
      x.emplace_back(k, core::to_si(p.unit, sub.required_double(k, p.rule)));
  }
  // A key whose value the file's reader interprets itself (`shape` says what it holds, for the
  // reference): its presence, and a required one's absence is refused at the table.
  void nested(const core::Param& p, bool& present, std::string_view /*shape*/) const {
    present = t_.has(p.key);
    if (p.required && !present) t_.fail(p.key, "missing required key");
  }
  template <class E, std::size_t K>
  void choice(const core::Param& p, E& x, const core::NameTable<E, K>& names) const {
    if (p.required || t_.has(p.key)) {
      x = t_.required_enum(p.key, names);
      return;
    }
    for (const auto& [spelling, value] : names)
      if (value == x) log_default(p, {LoggedValue::string, 0, 0.0, std::string(spelling)});
  }
  template <class F>
  void when(bool active, std::string_view /*condition*/, F&& describe_more) {
    if (active) describe_more();
  }

  const TomlTableReader& table() const { return t_; }

 private:
  void log_default(const core::Param& p, LoggedValue v) const {
    if (t_.log_target().log) t_.log_value(p.key, std::move(v));
  }

  const TomlTableReader& t_;
};

// The same through a whole description, for the common case.
template <class S>
void read_described(const TomlTableReader& table, S& s) {
  TomlParams in(table);
  describe(in, s);
}

}  // namespace dicamp::campaign
