#include "campaign/config/toml_reader.hpp"

// Debian ships toml++ 3.3 as a compiled shared library; its CMake target and pkg-config file add
// -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1, and its symbols live in the exceptions ABI namespace
// (toml::v3::ex). This file is the only one that includes toml++, so the configuration cannot
// diverge between translation units; these checks catch a build that drops the definitions.
#include <toml++/toml.h>
#if TOML_HEADER_ONLY
#error "use Debian's compiled toml++: TOML_HEADER_ONLY=0 (link tomlplusplus::tomlplusplus)"
#endif
#if !TOML_EXCEPTIONS
#error "Debian's libtomlplusplus is built with exceptions (toml::v3::ex); TOML_EXCEPTIONS must be 1"
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

namespace detail {

struct TomlDoc {
  std::string path;
  toml::table root;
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

}  // namespace detail

namespace {

using detail::TomlTableState;

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string toml_quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// A key as it appears in a dotted path: bare if it can be, quoted otherwise.
std::string key_part(std::string_view key) {
  const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  return bare ? std::string(key) : toml_quoted(key);
}

// Short TOML-like rendering of a value for messages.
std::string render(const toml::node& node) {
  constexpr std::size_t kMax = 60;
  std::string out;
  if (const auto* s = node.as_string()) {
    out = toml_quoted(s->get());
  } else if (const auto* i = node.as_integer()) {
    out = std::to_string(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    out = format_number(f->get());
  } else if (const auto* b = node.as_boolean()) {
    out = b->get() ? "true" : "false";
  } else if (const auto* a = node.as_array()) {
    out = "[";
    for (std::size_t k = 0; k < a->size() && out.size() <= kMax; ++k) {
      if (k) out += ", ";
      out += render(*a->get(k));
    }
    out += "]";
  } else if (node.is_table()) {
    out = "{...}";
  } else {
    std::ostringstream os;
    if (const auto* d = node.as_date())
      os << *d;
    else if (const auto* t = node.as_time())
      os << *t;
    else if (const auto* dt = node.as_date_time())
      os << *dt;
    out = os.str();
  }
  if (out.size() > kMax) out = out.substr(0, kMax - 3) + "...";
  return out;
}

int line_of_node(const toml::node& node, int fallback) {
  const auto line = static_cast<int>(node.source().begin.line);
  return line > 0 ? line : fallback;
}

std::string dotted_of(const TomlTableState& s, std::string_view key) {
  return s.prefix.empty() ? key_part(key) : s.prefix + "." + key_part(key);
}

std::string location(const TomlTableState& s, int line) {
  return s.doc->path + ":" + std::to_string(line) + ": ";
}

void mark(TomlTableState& s, std::string_view key) {
  if (std::find(s.used.begin(), s.used.end(), key) == s.used.end()) s.used.emplace_back(key);
}

// Marks the key as valid and returns its node, or nullptr if absent.
const toml::node* lookup(TomlTableState& s, std::string_view key) {
  mark(s, key);
  return s.table->get(key);
}

// "file:line: dotted = value: rule" for a present value.
[[noreturn]] void fail_value(const TomlTableState& s, const std::string& dotted,
                             const toml::node& node, std::string_view rule) {
  throw InputError(location(s, line_of_node(node, s.line)) + dotted + " = " + render(node) + ": " +
                   std::string(rule));
}

// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void fail_missing(const TomlTableState& s, std::string_view key) {
  // A present key that no loader asked for and that is close to the missing one is most likely
  // its misspelling: say so, with its line, instead of only "missing".
  std::string hint;
  std::size_t best = std::max<std::size_t>(2, key.size() / 4) + 1;
  for (const auto& [k, node] : *s.table) {
    const std::string_view name = k.str();
    if (std::find(s.used.begin(), s.used.end(), name) != s.used.end()) continue;
    if (const std::size_t d = edit_distance(name, key); d < best) {
      best = d;
      hint = " (found unknown key '" + std::string(name) + "' at line " +
             std::to_string(line_of_node(node, s.line)) + ": misspelt?)";
    }
  }
  throw InputError(location(s, s.line) + dotted_of(s, key) + ": missing required key" + hint);
}

double number_of(const TomlTableState& s, const std::string& dotted, const toml::node& node,
                 const Rule& rule) {
  double v;
  if (const auto* i = node.as_integer())
    v = static_cast<double>(i->get());
  else if (const auto* f = node.as_floating_point())
    v = f->get();
  else
    fail_value(s, dotted, node, "expected a number");
  if (!std::isfinite(v)) fail_value(s, dotted, node, "must be a finite number");
  if (!rule.allows(v)) fail_value(s, dotted, node, rule.describe());
  return v;
}

std::int64_t integer_of(const TomlTableState& s, const std::string& dotted, const toml::node& node,
                        const Rule& rule) {
  const auto* i = node.as_integer();
  if (i == nullptr) fail_value(s, dotted, node, "expected an integer");
  const std::int64_t v = i->get();
  if (!rule.allows(static_cast<double>(v))) fail_value(s, dotted, node, rule.describe());
  return v;
}

bool bool_of(const TomlTableState& s, const std::string& dotted, const toml::node& node) {
  const auto* b = node.as_boolean();
  if (b == nullptr) fail_value(s, dotted, node, "expected true or false");
  return b->get();
}

std::string string_of(const TomlTableState& s, const std::string& dotted, const toml::node& node) {
  const auto* str = node.as_string();
  if (str == nullptr) fail_value(s, dotted, node, "expected a string");
  return str->get();
}

std::shared_ptr<TomlTableState> child_state(const TomlTableState& parent, const toml::table& table,
                                            std::string prefix) {
  auto child = std::make_shared<TomlTableState>();
  child->doc = parent.doc;
  child->table = &table;
  child->prefix = std::move(prefix);
  child->line = line_of_node(table, parent.line);
  return child;
}

}  // namespace

std::string name_problem(std::string_view s, std::size_t max_length, bool allow_slash) {
  if (s.empty()) return "must not be empty";
  if (s.size() > max_length)
    return "must be at most " + std::to_string(max_length) + " characters (it has " +
           std::to_string(s.size()) + "; it becomes a name)";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "must not contain control characters (it becomes a name)";
    if (c == '/' && !allow_slash) return "must not contain '/' (it becomes a name)";
  }
  return {};
}

// ---- TomlDocument ----------------------------------------------------------------------------

TomlDocument TomlDocument::parse_string(std::string_view text, const std::string& path) {
  auto doc = std::make_shared<detail::TomlDoc>();
  doc->path = path;
  try {
    doc->root = toml::parse(text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  TomlDocument out;
  out.root_ = std::make_shared<TomlTableState>();
  out.root_->doc = doc;
  out.root_->table = &doc->root;
  out.root_->line = 1;
  return out;
}

TomlDocument TomlDocument::parse_file(const std::string& path) {
  return parse_string(read_input_file(path), path);
}

const std::string& TomlDocument::path() const { return root_->doc->path; }

TomlTableReader TomlDocument::root() const { return TomlTableReader(root_); }

// ---- TomlTableReader -------------------------------------------------------------------------

TomlTableReader::TomlTableReader(std::shared_ptr<TomlTableState> state)
    : state_(std::move(state)) {}

const std::string& TomlTableReader::file() const { return state_->doc->path; }
const std::string& TomlTableReader::prefix() const { return state_->prefix; }
std::string TomlTableReader::dotted(std::string_view key) const { return dotted_of(*state_, key); }
int TomlTableReader::line() const { return state_->line; }

double TomlTableReader::required_double(std::string_view key, const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  return number_of(*state_, dotted(key), *node, rule);
}

double TomlTableReader::optional_double(std::string_view key, double fallback,
                                        const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  return node == nullptr ? fallback : number_of(*state_, dotted(key), *node, rule);
}

std::int64_t TomlTableReader::required_int64(std::string_view key, const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  return integer_of(*state_, dotted(key), *node, rule);
}

std::int64_t TomlTableReader::optional_int64(std::string_view key, std::int64_t fallback,
                                             const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  return node == nullptr ? fallback : integer_of(*state_, dotted(key), *node, rule);
}

bool TomlTableReader::required_bool(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  return bool_of(*state_, dotted(key), *node);
}

bool TomlTableReader::optional_bool(std::string_view key, bool fallback) const {
  const toml::node* node = lookup(*state_, key);
  return node == nullptr ? fallback : bool_of(*state_, dotted(key), *node);
}

std::string TomlTableReader::required_string(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  return string_of(*state_, dotted(key), *node);
}

std::string TomlTableReader::optional_string(std::string_view key, std::string fallback) const {
  const toml::node* node = lookup(*state_, key);
  return node == nullptr ? std::move(fallback) : string_of(*state_, dotted(key), *node);
}

std::vector<double> TomlTableReader::double_array(std::string_view key, std::size_t expected_size,
                                                  const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  const std::string name = dotted(key);
  const auto* array = node->as_array();
  if (array == nullptr) fail_value(*state_, name, *node, "expected an array of numbers");
  if (expected_size != 0 && array->size() != expected_size)
    fail_value(*state_, name, *node,
               "expected " + std::to_string(expected_size) + " numbers, got " +
                   std::to_string(array->size()));
  std::vector<double> out;
  out.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i)
    out.push_back(number_of(*state_, name + "[" + std::to_string(i) + "]", *array->get(i), rule));
  return out;
}

std::vector<std::string> TomlTableReader::string_array(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) return {};
  const std::string name = dotted(key);
  const auto* array = node->as_array();
  if (array == nullptr) fail_value(*state_, name, *node, "expected an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* str = array->get(i)->as_string();
    if (str == nullptr)
      fail_value(*state_, name + "[" + std::to_string(i) + "]", *array->get(i), "expected a string");
    out.push_back(str->get());
  }
  return out;
}

std::vector<std::string> TomlTableReader::keys() const {
  std::vector<std::pair<int, std::string>> found;
  for (const auto& [k, node] : *state_->table)
    found.emplace_back(static_cast<int>(node.source().begin.line), std::string(k.str()));
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::optional<TomlTableReader> TomlTableReader::optional_table(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) return std::nullopt;
  if (const auto it = state_->child_tables.find(key); it != state_->child_tables.end())
    return TomlTableReader(it->second);
  const auto* table = node->as_table();
  if (table == nullptr) fail_value(*state_, dotted(key), *node, "expected a table");
  auto child = child_state(*state_, *table, dotted(key));
  state_->child_tables.emplace(std::string(key), child);
  return TomlTableReader(std::move(child));
}

TomlTableReader TomlTableReader::required_table(std::string_view key) const {
  auto table = optional_table(key);
  if (!table) fail_missing(*state_, key);
  return std::move(*table);
}

std::vector<TomlTableReader> TomlTableReader::table_array(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  std::vector<TomlTableReader> out;
  if (node == nullptr) return out;
  auto it = state_->child_arrays.find(key);
  if (it == state_->child_arrays.end()) {
    const auto* array = node->as_array();
    if (array == nullptr || !(array->empty() || array->is_array_of_tables()))
      fail_value(*state_, dotted(key), *node, "expected an array of tables");
    std::vector<std::shared_ptr<TomlTableState>> children;
    for (std::size_t i = 0; i < array->size(); ++i)
      children.push_back(child_state(*state_, *array->get(i)->as_table(),
                                     dotted(key) + "[" + std::to_string(i) + "]"));
    it = state_->child_arrays.emplace(std::string(key), std::move(children)).first;
  }
  for (const auto& child : it->second) out.push_back(TomlTableReader(child));
  return out;
}

std::string TomlTableReader::path_relative_to_file(std::string_view key) const {
  const std::string value = required_string(key);
  if (value.empty()) fail(key, "must not be empty");
  const std::filesystem::path p(value);
  if (p.is_absolute()) return value;
  return (std::filesystem::path(file()).parent_path() / p).lexically_normal().string();
}

std::string TomlTableReader::existing_file(std::string_view key) const {
  const std::string path = path_relative_to_file(key);
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    fail(key, "no such file: " + std::filesystem::absolute(path, ec).lexically_normal().string());
  if (std::filesystem::is_directory(st)) fail(key, path + ": is a directory, not a file");
  return path;
}

std::string TomlTableReader::required_name(std::string_view key, std::size_t max_length,
                                           bool allow_slash) const {
  std::string s = required_string(key);
  if (const std::string why = name_problem(s, max_length, allow_slash); !why.empty()) fail(key, why);
  return s;
}

std::string TomlTableReader::optional_name(std::string_view key, std::string fallback,
                                           std::size_t max_length, bool allow_slash) const {
  if (!has(key)) return fallback;
  return required_name(key, max_length, allow_slash);
}

std::size_t TomlTableReader::enum_index(std::string_view key,
                                        std::span<const std::string_view> names) const {
  std::string valid = "valid values are ";
  for (std::size_t i = 0; i < names.size(); ++i) valid += (i ? ", " : "") + std::string(names[i]);
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  const auto* str = node->as_string();
  if (str == nullptr) fail_value(*state_, dotted(key), *node, "expected a string (" + valid + ")");
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == str->get()) return i;
  fail_value(*state_, dotted(key), *node, "unknown value (" + valid + ")");
}

bool TomlTableReader::has(std::string_view key) const { return lookup(*state_, key) != nullptr; }

int TomlTableReader::line_of(std::string_view key) const {
  const toml::node* node = state_->table->get(key);
  return node == nullptr ? state_->line : line_of_node(*node, state_->line);
}

void TomlTableReader::fail(std::string_view key, std::string_view rule) const {
  const toml::node* node = state_->table->get(key);
  if (node != nullptr) fail_value(*state_, dotted(key), *node, rule);
  throw InputError(location(*state_, state_->line) + dotted(key) + ": " + std::string(rule));
}

void TomlTableReader::finish() const {
  const TomlTableState& s = *state_;
  struct Unknown {
    std::string key;
    int line;
  };
  std::vector<Unknown> unknown;
  for (const auto& [key, node] : *s.table) {
    if (std::find(s.used.begin(), s.used.end(), key.str()) != s.used.end()) continue;
    const auto key_line = static_cast<int>(key.source().begin.line);
    unknown.push_back(
        {std::string(key.str()), key_line > 0 ? key_line : line_of_node(node, s.line)});
  }
  if (!unknown.empty()) {
    std::stable_sort(unknown.begin(), unknown.end(),
                     [](const Unknown& a, const Unknown& b) { return a.line < b.line; });
    std::string msg =
        location(s, unknown.front().line) + dotted(unknown.front().key) + ": unknown key (";
    if (s.used.empty()) {
      msg += "no keys are expected here";
    } else {
      msg += "valid keys: ";
      for (std::size_t i = 0; i < s.used.size(); ++i) msg += (i ? ", " : "") + key_part(s.used[i]);
    }
    msg += ")";
    for (std::size_t i = 1; i < unknown.size(); ++i)
      msg += (i == 1 ? "; also unknown: " : ", ") + dotted(unknown[i].key) + " (line " +
             std::to_string(unknown[i].line) + ")";
    throw InputError(msg);
  }
  // Then every table handed out, in file order so the first error reported is the first one.
  std::vector<std::shared_ptr<TomlTableState>> children;
  for (const auto& [key, child] : s.child_tables) children.push_back(child);
  for (const auto& [key, array] : s.child_arrays)
    children.insert(children.end(), array.begin(), array.end());
  std::stable_sort(children.begin(), children.end(),
                   [](const auto& a, const auto& b) { return a->line < b->line; });
  for (const auto& child : children) TomlTableReader(child).finish();
}

}  // namespace dicamp::campaign
