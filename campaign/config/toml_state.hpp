// The toml++ side of the TOML reader (toml_reader.hpp is the interface; this header is private
// to toml_document.cpp and toml_reader.cpp, the only files that include it): the parsed
// document, each table's state and the value conversions and messages the readers share.
//
// Debian ships toml++ 3.3 as a compiled shared library; its CMake target and pkg-config file add
// -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1, and its symbols live in the exceptions ABI namespace
// (toml::v3::ex). Only this header includes toml++, so the configuration cannot diverge between
// translation units; these checks catch a build that drops the definitions.
#pragma once

#include <toml++/toml.h>
#if TOML_HEADER_ONLY
#error "use Debian's compiled toml++: TOML_HEADER_ONLY=0 (link tomlplusplus::tomlplusplus)"
#endif
#if !TOML_EXCEPTIONS
#error "Debian's libtomlplusplus is built with exceptions (toml::v3::ex); TOML_EXCEPTIONS must be 1"
#endif

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/config/key_error.hpp"
#include "campaign/config/parameter_log.hpp"
#include "campaign/config/toml_overlay.hpp"
#include "campaign/config/toml_reader.hpp"

namespace dicamp::campaign::detail {

struct TomlDoc {
  std::string path;
  toml::table parsed;                 // the parsed text (parse_string)
  const toml::table* root = &parsed;  // or a table parsed elsewhere (view)
  std::shared_ptr<const void> keep;   // what keeps a viewed table alive
  LogTarget log;                      // where the values read go (none: log.log == nullptr)
  std::shared_ptr<const TomlOverlay> overlay;  // values set over the document's (or none)
};

struct TomlTableState {
  std::shared_ptr<const TomlDoc> doc;
  const toml::table* table = nullptr;
  std::string prefix;
  int line = 1;
  std::vector<std::string> used;  // keys asked about, in the order first asked
  std::map<std::string, std::shared_ptr<TomlTableState>, std::less<>> child_tables;
  std::map<std::string, std::vector<std::shared_ptr<TomlTableState>>, std::less<>> child_arrays;
};

// The node's line in its file, or fallback where toml++ has none.
int line_of_node(const toml::node& node, int fallback);
std::string dotted_of(const TomlTableState& s, std::string_view key);
// Marks the key as valid and returns its node (the overlay's where it sets one), or nullptr if
// absent.
const toml::node* lookup(TomlTableState& s, std::string_view key);
// The same without marking it.
const toml::node* peek(const TomlTableState& s, std::string_view key);
// KeyError "file:line: dotted = value: rule" for a present value; "dotted[element] = ..." for
// an element of the array at `dotted`.
[[noreturn]] void fail_value(const TomlTableState& s, const std::string& dotted,
                             const toml::node& node, std::string_view rule, int element = -1);
// KeyError at `dotted` (element `element`) of the document, at `line`; at the campaign's line
// and key instead where an overlay value is it or holds it.
[[noreturn]] void throw_key_error(const TomlTableState& s, int line, const std::string& dotted,
                                  int element, const std::string& detail);
// "file:line: dotted: missing required key", with a hint at a misspelt key near it.
[[noreturn]] void fail_missing(const TomlTableState& s, std::string_view key);
double number_of(const TomlTableState& s, const std::string& dotted, const toml::node& node,
                 const Rule& rule, int element = -1);
std::int64_t integer_of(const TomlTableState& s, const std::string& dotted, const toml::node& node,
                        const Rule& rule);
bool bool_of(const TomlTableState& s, const std::string& dotted, const toml::node& node);
std::string string_of(const TomlTableState& s, const std::string& dotted, const toml::node& node);
// The state of a table handed out from parent (its line that of the table's header).
std::shared_ptr<TomlTableState> child_state(const TomlTableState& parent, const toml::table& table,
                                            std::string prefix);

}  // namespace dicamp::campaign::detail
