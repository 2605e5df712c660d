// The resolved parameters of a case as its readers read them (README "Case identity"): every
// value a TOML reader returns, defaults of absent keys included, under its dotted key
// ("motion.heading_deg", "aircraft_file.station[1].oleo.gas_volume_m3"). It is the case's
// canonical dump: the planner hashes it into the case id, and the run stores it as
// /case/parameters. Two cases whose files spell the same values differently (1 and 1.0, a key
// left at its default or set to it, keys in another order, comments) have the same dump, so
// they are one case; any value that reaches the solver is in it.
//
// A file the case reads (an RAO table, a measured motion record) enters by its content
// checksum, not its path: a changed table is a different case, a moved one the same.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>

namespace dicamp::campaign {

// One value as read: booleans as integers 0/1 (as /case/parameters stores them); a string as
// written; a literal is text that is its own canonical form (an array "[1, 2.5]", a file's
// content checksum "fnv1a64:...").
struct LoggedValue {
  enum Kind { integer, number, string, literal } kind = literal;
  std::int64_t integer_value = 0;
  double number_value = 0.0;
  std::string text_value;
};

class ParameterLog {
 public:
  void add(std::string key, LoggedValue v) {
    values_.insert_or_assign(std::move(key), std::move(v));
  }
  void erase(std::string_view key);
  // Adds every entry of `other` (a file's values read once and remembered).
  void merge(const ParameterLog& other);
  // The entries by key (sorted; a key read twice holds its last read, which is the same value).
  const std::map<std::string, LoggedValue, std::less<>>& entries() const { return values_; }
  // "key = value\n" per entry, values in the shortest text that reads back to the same double
  // (core::number_text): the bytes the case id hashes.
  std::string canonical_text() const;

 private:
  std::map<std::string, LoggedValue, std::less<>> values_;
};

// Where a document's reads go: the log and the prefix of their keys ("aircraft_file.").
struct LogTarget {
  ParameterLog* log = nullptr;
  std::string prefix;
};

// The canonical text of one value ("3.5", "42", "\"gas\"" quoted, "[1, 2]").
std::string logged_text(const LoggedValue& v);
std::string quoted_text(std::string_view s);
// An array of numbers as the log holds it: "[1, 2.5]" in the shortest exact texts.
std::string number_list_text(std::span<const double> v);

}  // namespace dicamp::campaign
