// The TomlTableReader methods: typed, rule-checked reads of one table's keys, its sub-tables and
// the final check for unknown keys (toml_document.cpp holds the toml++ plumbing they share).
#include "campaign/config/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "campaign/config/toml_state.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

using namespace detail;

namespace {

// A read file enters a case's parameters by its content (parameter_log.hpp). A campaign reads
// the same RAO table for each of its thousands of cases: it is checksummed once per process
// while its size and modification time stay the same.
std::string cached_file_checksum(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string key = fs::absolute(path, ec).lexically_normal().string();
  const auto size = fs::file_size(path, ec);
  const auto mtime =
      static_cast<long long>(fs::last_write_time(path, ec).time_since_epoch().count());
  struct Entry {
    std::uintmax_t size;
    long long mtime;
    std::string checksum;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  {
    const std::lock_guard lock(mutex);
    if (const auto it = cache.find(key);
        it != cache.end() && it->second.size == size && it->second.mtime == mtime)
      return it->second.checksum;
  }
  std::string sum = file_checksum(path);
  const std::lock_guard lock(mutex);
  cache.insert_or_assign(key, Entry{size, mtime, sum});
  return sum;
}

}  // namespace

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
  const double x = number_of(*state_, dotted(key), *node, rule);
  log_number(key, x);
  return x;
}

double TomlTableReader::optional_double(std::string_view key, double fallback,
                                        const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  const double x = node == nullptr ? fallback : number_of(*state_, dotted(key), *node, rule);
  log_number(key, x);
  return x;
}

std::int64_t TomlTableReader::required_int64(std::string_view key, const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  const std::int64_t x = integer_of(*state_, dotted(key), *node, rule);
  log_integer(key, x);
  return x;
}

std::int64_t TomlTableReader::optional_int64(std::string_view key, std::int64_t fallback,
                                             const Rule& rule) const {
  const toml::node* node = lookup(*state_, key);
  const std::int64_t x = node == nullptr ? fallback : integer_of(*state_, dotted(key), *node, rule);
  log_integer(key, x);
  return x;
}

bool TomlTableReader::required_bool(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  const bool x = bool_of(*state_, dotted(key), *node);
  log_integer(key, x ? 1 : 0);
  return x;
}

bool TomlTableReader::optional_bool(std::string_view key, bool fallback) const {
  const toml::node* node = lookup(*state_, key);
  const bool x = node == nullptr ? fallback : bool_of(*state_, dotted(key), *node);
  log_integer(key, x ? 1 : 0);
  return x;
}

std::string TomlTableReader::required_string(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) fail_missing(*state_, key);
  std::string x = string_of(*state_, dotted(key), *node);
  log_quoted(key, x);
  return x;
}

std::string TomlTableReader::optional_string(std::string_view key, std::string fallback) const {
  const toml::node* node = lookup(*state_, key);
  std::string x = node == nullptr ? std::move(fallback) : string_of(*state_, dotted(key), *node);
  log_quoted(key, x);
  return x;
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
    out.push_back(number_of(*state_, name, *array->get(i), rule, static_cast<int>(i)));
  if (state_->doc->log.log) log_literal(key, number_list_text(out));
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
      fail_value(*state_, name, *array->get(i), "expected a string", static_cast<int>(i));
    out.push_back(str->get());
  }
  if (state_->doc->log.log) {
    std::string text = "[";
    for (std::size_t i = 0; i < out.size(); ++i) text += (i ? ", " : "") + quoted_text(out[i]);
    log_literal(key, text + "]");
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
  if (const auto& overlay = state_->doc->overlay)
    for (const auto& a : overlay->added_under(state_->prefix))
      if (!state_->table->contains(a.key)) out.push_back(a.key);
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

TomlTableReader TomlTableReader::table_or_defaults(std::string_view key) const {
  if (auto t = optional_table(key)) return std::move(*t);
  static const toml::table kEmpty;
  return TomlTableReader(child_state(*state_, kEmpty, dotted(key)));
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
  if (state_->doc->log.log) log_literal(key, cached_file_checksum(path));
  return path;
}

std::string TomlTableReader::required_name(std::string_view key, std::size_t max_length,
                                           bool allow_slash) const {
  std::string s = required_string(key);
  if (const std::string why = name_problem(s, max_length, allow_slash); !why.empty())
    fail(key, why);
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
    if (names[i] == str->get()) {
      log_quoted(key, names[i]);
      return i;
    }
  fail_value(*state_, dotted(key), *node, "unknown value (" + valid + ")");
}

bool TomlTableReader::has(std::string_view key) const { return lookup(*state_, key) != nullptr; }

namespace {

bool finite_number(const toml::node& n) {
  if (n.is_integer()) return true;
  const auto* f = n.as_floating_point();
  return f != nullptr && std::isfinite(f->get());
}

// The empty array reads as numbers (double_array), not as tables or strings: one answer each.
TomlKind array_kind(const toml::array& a) {
  const auto all = [&a](auto&& holds) { return std::all_of(a.begin(), a.end(), holds); };
  if (all([](const toml::node& n) { return finite_number(n); })) return TomlKind::number_array;
  if (a.is_array_of_tables()) return TomlKind::table_array;
  if (all([](const toml::node& n) { return n.is_string(); })) return TomlKind::string_array;
  return TomlKind::other;
}

}  // namespace

TomlKind TomlTableReader::kind(std::string_view key) const {
  const toml::node* node = lookup(*state_, key);
  if (node == nullptr) return TomlKind::absent;
  if (node->is_integer()) return TomlKind::integer;
  if (node->is_floating_point()) return finite_number(*node) ? TomlKind::number : TomlKind::other;
  if (node->is_boolean()) return TomlKind::boolean;
  if (node->is_string()) return TomlKind::string;
  if (node->is_table()) return TomlKind::table;
  if (const auto* a = node->as_array()) return array_kind(*a);
  return TomlKind::other;
}

int TomlTableReader::line_of(std::string_view key) const {
  const toml::node* node = peek(*state_, key);
  return node == nullptr ? state_->line : line_of_node(*node, state_->line);
}

void TomlTableReader::fail(std::string_view key, std::string_view rule) const {
  const toml::node* node = peek(*state_, key);
  if (node != nullptr) fail_value(*state_, dotted(key), *node, rule);
  throw_key_error(*state_, state_->line, dotted(key), -1, ": " + std::string(rule));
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
  // The keys an overlay gives this table that no reader asked about: named first, where the
  // campaign set them (the file's own lines are of another file).
  std::vector<TomlOverlay::Added> unknown_set;
  if (s.doc->overlay)
    for (auto& a : s.doc->overlay->added_under(s.prefix))
      if (std::find(s.used.begin(), s.used.end(), a.key) == s.used.end())
        unknown_set.push_back(std::move(a));
  const auto unknown_key_text = [&s] {
    std::string msg = ": unknown key (";
    if (s.used.empty()) {
      msg += "no keys are expected here";
    } else {
      msg += "valid keys: ";
      for (std::size_t i = 0; i < s.used.size(); ++i)
        msg += (i ? ", " : "") + toml_key_text(s.used[i]);
    }
    return msg + ")";
  };
  if (!unknown_set.empty()) {
    const OverlayOrigin& o = *unknown_set.front().origin;
    throw KeyError(o.file, o.line, o.display, -1, unknown_key_text());
  }
  if (!unknown.empty()) {
    std::stable_sort(unknown.begin(), unknown.end(),
                     [](const Unknown& a, const Unknown& b) { return a.line < b.line; });
    std::string msg = unknown_key_text();
    for (std::size_t i = 1; i < unknown.size(); ++i)
      msg += (i == 1 ? "; also unknown: " : ", ") + dotted(unknown[i].key) + " (line " +
             std::to_string(unknown[i].line) + ")";
    throw_key_error(s, unknown.front().line, dotted(unknown.front().key), -1, msg);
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

namespace dicamp::campaign {

const LogTarget& TomlTableReader::log_target() const { return state_->doc->log; }

void TomlTableReader::log_value(std::string_view key, LoggedValue v) const {
  const LogTarget& t = state_->doc->log;
  if (t.log) t.log->add(t.prefix + dotted(key), std::move(v));
}

void TomlTableReader::log_literal(std::string_view key, std::string_view s) const {
  if (!state_->doc->log.log) return;
  log_value(key, {LoggedValue::literal, 0, 0.0, std::string(s)});
}

void TomlTableReader::log_quoted(std::string_view key, std::string_view s) const {
  if (!state_->doc->log.log) return;
  log_value(key, {LoggedValue::string, 0, 0.0, std::string(s)});
}

void TomlTableReader::log_number(std::string_view key, double x) const {
  if (!state_->doc->log.log) return;
  log_value(key, {LoggedValue::number, 0, x, {}});
}

void TomlTableReader::log_integer(std::string_view key, std::int64_t x) const {
  if (!state_->doc->log.log) return;
  log_value(key, {LoggedValue::integer, x, 0.0, {}});
}

}  // namespace dicamp::campaign
