// Strict TOML configuration reading on toml++ (kept out of this header): every error at a key
// is a KeyError (key_error.hpp: an InputError that keeps file, line and dotted key as fields),
// in the form
//   configs/quickstart.toml:14: sea_states[2].hs_m = -1: must be > 0
//   case.toml:7: hull.lenght_m: unknown key (valid keys: length_m, beam_m)
//   case.toml:3: hull.beam_m: missing required key
//
// Usage: one TomlTableReader per table; every key the loader asks about (read, has(), an
// optional_* that fell back) becomes a valid key; finish() rejects all others.
//
//   const TomlDocument doc = TomlDocument::parse_file(path);
//   const TomlTableReader root = doc.root();
//   const TomlTableReader hull = root.required_table("hull");
//   ship.length_m = hull.required_double("length_m", Rule::positive());
//   for (const TomlTableReader& s : root.table_array("sea_states")) ...
//   root.finish();  // checks root and, recursively, every table handed out from it
//
// Keys are single TOML keys (no dotted traversal): use required_table() to descend.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "campaign/config/parameter_log.hpp"
#include "core/param.hpp"

namespace dicamp::campaign {

// A numeric bound (core/param.hpp, where the parameter descriptions that carry it live).
using Rule = core::Rule;

// Strings that become names (channel and HDF5 object names, case and file names): at most
// this many bytes.
inline constexpr std::size_t kMaxNameLength = 64;

// Why `s` cannot be a name, or "" when it can: empty, longer than max_length, a control
// character (NUL included), or (unless allow_slash) a '/'.
std::string name_problem(std::string_view s, std::size_t max_length = kMaxNameLength,
                         bool allow_slash = false);

namespace detail {
struct TomlDoc;
struct TomlTableState;
}  // namespace detail

class TomlOverlay;
struct TomlTableRef;  // toml_overlay.hpp

class TomlTableReader;

// Which read of TomlTableReader accepts a key's value (TomlTableReader::kind):
//   integer: required_int64 (and required_double); number: required_double (a finite float);
//   boolean: required_bool; string: required_string; table: optional_table;
//   table_array: table_array (a non-empty array of tables);
//   number_array: double_array (finite numbers; the empty array too);
//   string_array: string_array (a non-empty array of strings);
//   other: none of them (dates and times, NaN and inf, mixed or nested arrays).
enum class TomlKind {
  absent,
  integer,
  number,
  boolean,
  string,
  table,
  table_array,
  number_array,
  string_array,
  other
};

class TomlDocument {
 public:
  // InputError "no such file: path", or "path:line:col: <toml++ description>" on bad syntax.
  static TomlDocument parse_file(const std::string& path);
  // The same for text in memory; `path` is used in messages and for relative paths.
  static TomlDocument parse_string(std::string_view text, const std::string& path);
  // The same, with every value its readers return (defaults of absent keys included) recorded
  // in `target` under its dotted key (parameter_log.hpp).
  static TomlDocument parse_string(std::string_view text, const std::string& path, LogTarget target,
                                   std::shared_ptr<const TomlOverlay> overlay = nullptr);
  // A table parsed elsewhere (the campaign's template, a file read once), read as a document
  // at `path` (its messages, its relative paths), with `overlay`'s values over its own (the
  // planner's levels and phases: toml_overlay.hpp).
  static TomlDocument view(const TomlTableRef& root, const std::string& path, LogTarget target,
                           std::shared_ptr<const TomlOverlay> overlay);

  const std::string& path() const;
  // The root table. Every call returns a handle on the same reader state.
  TomlTableReader root() const;

 private:
  explicit TomlDocument(std::shared_ptr<const detail::TomlDoc> doc);
  std::shared_ptr<detail::TomlTableState> root_;
};

// A handle on one table of a document: copies share the record of keys read and keep the
// document alive. Reading methods are const (the record is bookkeeping, not table state).
class TomlTableReader {
 public:
  const std::string& file() const;
  const std::string& prefix() const;               // "", "hull", "gear.stations[1]"
  std::string dotted(std::string_view key) const;  // "gear.stations[1].x_m"
  int line() const;                                // line where the table starts (1 for the root)

  // Numbers: integers are accepted where doubles are asked; NaN and inf are rejected.
  double required_double(std::string_view key, const Rule& rule = {}) const;
  double optional_double(std::string_view key, double fallback, const Rule& rule = {}) const;
  std::int64_t required_int64(std::string_view key, const Rule& rule = {}) const;
  std::int64_t optional_int64(std::string_view key, std::int64_t fallback,
                              const Rule& rule = {}) const;
  bool required_bool(std::string_view key) const;
  bool optional_bool(std::string_view key, bool fallback) const;
  std::string required_string(std::string_view key) const;
  std::string optional_string(std::string_view key, std::string fallback) const;

  // Required array of numbers; expected_size 0 accepts any length (including empty).
  // `rule` applies to each element.
  std::vector<double> double_array(std::string_view key, std::size_t expected_size = 0,
                                   const Rule& rule = {}) const;

  // A string that becomes a name (name_problem() must be ""): the error names the key, e.g.
  // `ship.toml:3: ship.name = "a/b": must not contain '/' (it becomes a name)`.
  std::string required_name(std::string_view key, std::size_t max_length = kMaxNameLength,
                            bool allow_slash = false) const;
  std::string optional_name(std::string_view key, std::string fallback,
                            std::size_t max_length = kMaxNameLength,
                            bool allow_slash = false) const;

  // Sub-tables (standard, dotted-key or inline). Asking twice for the same key returns a handle
  // on the same reader, so keys read through either count.
  // Array of strings; empty when the key is absent.
  std::vector<std::string> string_array(std::string_view key) const;
  std::optional<TomlTableReader> optional_table(std::string_view key) const;
  // An optional table whose absence means "all defaults": the table, or an empty one under the
  // same prefix, so that its readers log the defaults of an absent table as they would of a
  // table spelt out at them (one case, one id: README "Case identity").
  TomlTableReader table_or_defaults(std::string_view key) const;
  TomlTableReader required_table(std::string_view key) const;
  // Array of tables ([[key]] or an inline array of inline tables), prefixes "key[i]".
  // Absent key: empty vector.
  std::vector<TomlTableReader> table_array(std::string_view key) const;

  // A required string naming a file, resolved against the TOML file's directory unless
  // absolute ("configs/a.toml" + "rao.csv" -> "configs/rao.csv"). Must not be empty.
  std::string path_relative_to_file(std::string_view key) const;
  // The same for a file that is read: it must exist and be a regular file, or the error names
  // this file's line and key as well as the missing one:
  //   case.toml:5: case.aircraft = "nope.toml": no such file: configs/cases/nope.toml
  std::string existing_file(std::string_view key) const;

  // Enumerations through one name table: {{"dry", Deck::dry}, {"wet", Deck::wet}}.
  // Error: `file:9: deck.surface = "wett": unknown value (valid values are dry, wet)`.
  template <class E, std::size_t K>
  E required_enum(std::string_view key,
                  const std::array<std::pair<std::string_view, E>, K>& names) const {
    std::array<std::string_view, K> n{};
    for (std::size_t i = 0; i < K; ++i) n[i] = names[i].first;
    return names[enum_index(key, n)].second;
  }
  template <class E, std::size_t K>
  E optional_enum(std::string_view key, E fallback,
                  const std::array<std::pair<std::string_view, E>, K>& names) const {
    if (has(key)) return required_enum(key, names);
    for (const auto& [name, v] : names)
      if (v == fallback) log_quoted(key, name);
    return fallback;
  }

  // The keys present in this table, in file order (for tables whose keys are data, such as
  // `terms = { "probe.radial" = 2.0e3 }`). Does not mark them as valid: read them.
  std::vector<std::string> keys() const;

  bool has(std::string_view key) const;       // also marks the key as valid
  TomlKind kind(std::string_view key) const;  // as has(), marks the key as valid
  int line_of(std::string_view key) const;    // line of the value, or of the table if absent

  // Raises a key-level InputError in the common format: "file:line: dotted = value: rule"
  // (value shown when the key is present), for checks the loader does itself.
  [[noreturn]] void fail(std::string_view key, std::string_view rule) const;

  // The document's parameter log, if it keeps one (a reader passes it on to the files it reads).
  const LogTarget& log_target() const;
  // Records a value under this table's dotted key, for a value a loader derives itself (a
  // file's content checksum); no-op without a log.
  void log_value(std::string_view key, LoggedValue v) const;

  // Throws InputError for the first key (by line) never asked about, listing the valid keys
  // and any further unknown keys; then finish()es every table handed out by this reader.
  void finish() const;

 private:
  friend class TomlDocument;
  explicit TomlTableReader(std::shared_ptr<detail::TomlTableState> state);
  std::size_t enum_index(std::string_view key, std::span<const std::string_view> names) const;
  void log_literal(std::string_view key, std::string_view s) const;
  void log_quoted(std::string_view key, std::string_view s) const;
  void log_number(std::string_view key, double x) const;
  void log_integer(std::string_view key, std::int64_t x) const;

  std::shared_ptr<detail::TomlTableState> state_;
};

// The name of `value` in an enum name table (for dumping resolved configs); "" if absent.
template <class E, std::size_t K>
std::string_view enum_name(E value, const std::array<std::pair<std::string_view, E>, K>& names) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return {};
}

}  // namespace dicamp::campaign
