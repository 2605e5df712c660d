// Reads described parameters (core/param.hpp) from one TOML table: the visitor that makes a
// description the file format. Every key is checked by the reader (strict keys, the rule of its
// description, file:line of the offending key); an absent optional key keeps the struct's
// initialiser, which is the documented default.
//
//   core::OleoParams o;
//   TomlParams in(table);
//   describe(in, o);      // every key of the [station.oleo] table the description names
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "campaign/config/toml_reader.hpp"
#include "core/name_table.hpp"
#include "core/param.hpp"

namespace dicamp::campaign {

class TomlParams {
 public:
  explicit TomlParams(const TomlTableReader& table) : t_(table) {}

  void number(const core::Param& p, double& x) const {
    if (p.required || t_.has(p.key)) x = core::to_si(p.unit, t_.required_double(p.key, p.rule));
  }
  template <class Int>
  requires std::is_integral_v<Int>
  void integer(const core::Param& p, Int& x) const {
    if (p.required || t_.has(p.key)) x = static_cast<Int>(t_.required_int64(p.key, p.rule));
  }
  void flag(const core::Param& p, bool& x) const {
    if (p.required || t_.has(p.key)) x = t_.required_bool(p.key);
  }
  void numbers(const core::Param& p, std::span<double> x) const {
    if (!p.required && !t_.has(p.key)) return;
    const auto v = t_.double_array(p.key, x.size(), p.rule);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = core::to_si(p.unit, v[i]);
  }
  void name(const core::Param& p, std::string& x) const {
    if (p.required || t_.has(p.key)) x = t_.required_name(p.key);
  }
  void text(const core::Param& p, std::string& x) const {
    if (p.required || t_.has(p.key)) x = t_.required_string(p.key);
  }
  template <class E, std::size_t K>
  void choice(const core::Param& p, E& x, const core::NameTable<E, K>& names) const {
    if (p.required || t_.has(p.key)) x = t_.required_enum(p.key, names);
  }
  template <class F>
  void when(bool active, std::string_view /*condition*/, F&& describe_more) {
    if (active) describe_more();
  }

  const TomlTableReader& table() const { return t_; }

 private:
  const TomlTableReader& t_;
};

// The same through a whole description, for the common case.
template <class S>
void read_described(const TomlTableReader& table, S& s) {
  TomlParams in(table);
  describe(in, s);
}

}  // namespace dicamp::campaign
