// The toml++ plumbing of the TOML reader: parsing a document, rendering values and keys for
// messages, and the per-table state the TomlTableReader methods (toml_reader.cpp) work on.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "campaign/config/toml_state.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {

using detail::TomlTableState;

namespace {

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

// Short TOML-like rendering of a value for messages.
std::string render(const toml::node& node) {
  constexpr std::size_t kMax = 60;
  std::string out;
  if (const auto* s = node.as_string()) {
    out = toml_quoted(s->get());
  } else if (const auto* i = node.as_integer()) {
    out = std::to_string(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    out = core::number_text(f->get());
  } else if (const auto* b = node.as_boolean()) {
    out = b->get() ? "true" : "false";
  } else if (const auto* a = node.as_array()) {
    out.assign(1, '[');  // not = "[": GCC 12 -O3 warns falsely (-Wrestrict)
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

void mark(TomlTableState& s, std::string_view key) {
  if (std::find(s.used.begin(), s.used.end(), key) == s.used.end()) s.used.emplace_back(key);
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

}  // namespace

std::string toml_key_text(std::string_view key) {
  const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  return bare ? std::string(key) : toml_quoted(key);
}

namespace detail {

int line_of_node(const toml::node& node, int fallback) {
  const auto line = static_cast<int>(node.source().begin.line);
  return line > 0 ? line : fallback;
}

std::string dotted_of(const TomlTableState& s, std::string_view key) {
  return s.prefix.empty() ? toml_key_text(key) : s.prefix + "." + toml_key_text(key);
}

const toml::node* peek(const TomlTableState& s, std::string_view key) {
  const toml::node* node = s.table->get(key);
  return s.doc->overlay ? s.doc->overlay->resolve(dotted_of(s, key), node) : node;
}

const toml::node* lookup(TomlTableState& s, std::string_view key) {
  mark(s, key);
  return peek(s, key);
}

[[noreturn]] void fail_value(const TomlTableState& s, const std::string& dotted,
                             const toml::node& node, std::string_view rule, int element) {
  int line = line_of_node(node, s.line);
  if (s.doc->overlay)
    if (const int l = s.doc->overlay->document_line(node)) line = l;
  throw_key_error(s, line, dotted, element, " = " + render(node) + ": " + std::string(rule));
}

// A value an overlay set (or one inside it) is wrong where the campaign set it: its line and
// key.
[[noreturn]] void throw_key_error(const TomlTableState& s, int line, const std::string& dotted,
                                  int element, const std::string& detail) {
  if (s.doc->overlay) {
    const TomlOverlay::Within w = s.doc->overlay->origin_of(dotted, element);
    if (w.origin)
      throw KeyError(w.origin->file, w.origin->line, w.origin->display + w.rest, element, detail);
  }
  throw KeyError(s.doc->path, line, dotted, element, detail);
}

[[noreturn]] void fail_missing(const TomlTableState& s, std::string_view key) {
  // A present key that no loader asked for and that is close to the missing one is most likely
  // its misspelling: say so, with its line, instead of only "missing".
  std::string hint;
  std::size_t best = std::max<std::size_t>(2, key.size() / 4) + 1;
  const auto candidate = [&](std::string_view name, const std::string& where) {
    if (std::find(s.used.begin(), s.used.end(), name) != s.used.end()) return;
    if (const std::size_t d = edit_distance(name, key); d < best) {
      best = d;
      hint = " (found unknown key '" + std::string(name) + "' at " + where + ": misspelt?)";
    }
  };
  for (const auto& [k, node] : *s.table)
    candidate(k.str(), "line " + std::to_string(line_of_node(node, s.line)));
  if (const auto& overlay = s.doc->overlay) {
    // The campaign's keys of this table are candidates too, at their lines; and a table only
    // the campaign makes lacks the key where the campaign made it.
    for (const auto& a : overlay->added_under(s.prefix))
      candidate(a.key, a.origin->file + ":" + std::to_string(a.line));
    if (const OverlayOrigin* t = overlay->created_table(s.prefix))
      throw KeyError(t->file, t->line, t->display, -1,
                     ": makes [" + s.prefix + "], which the file lacks, without its " +
                         std::string(toml_key_text(key)) + ": missing required key" + hint);
  }
  throw_key_error(s, s.line, dotted_of(s, key), -1, ": missing required key" + hint);
}

double number_of(const TomlTableState& s, const std::string& dotted, const toml::node& node,
                 const Rule& rule, int element) {
  double v;
  if (const auto* i = node.as_integer())
    v = static_cast<double>(i->get());
  else if (const auto* f = node.as_floating_point())
    v = f->get();
  else
    fail_value(s, dotted, node, "expected a number", element);
  if (!std::isfinite(v)) fail_value(s, dotted, node, "must be a finite number", element);
  if (!rule.allows(v)) fail_value(s, dotted, node, rule.describe(), element);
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

}  // namespace detail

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
  return parse_string(text, path, {});
}

TomlDocument TomlDocument::parse_string(std::string_view text, const std::string& path,
                                        LogTarget target,
                                        std::shared_ptr<const TomlOverlay> overlay) {
  auto doc = std::make_shared<detail::TomlDoc>();
  doc->path = path;
  doc->log = std::move(target);
  doc->overlay = std::move(overlay);
  try {
    doc->parsed = toml::parse(text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  return TomlDocument(std::move(doc));
}

TomlDocument TomlDocument::view(const TomlTableRef& root, const std::string& path, LogTarget target,
                                std::shared_ptr<const TomlOverlay> overlay) {
  auto doc = std::make_shared<detail::TomlDoc>();
  doc->path = path;
  doc->root = root.table;
  doc->keep = root.owner;
  doc->log = std::move(target);
  doc->overlay = std::move(overlay);
  return TomlDocument(std::move(doc));
}

TomlDocument::TomlDocument(std::shared_ptr<const detail::TomlDoc> doc) {
  root_ = std::make_shared<TomlTableState>();
  root_->table = doc->root;
  root_->doc = std::move(doc);
  root_->line = 1;
}

TomlDocument TomlDocument::parse_file(const std::string& path) {
  return parse_string(read_input_file(path), path);
}

const std::string& TomlDocument::path() const { return root_->doc->path; }

TomlTableReader TomlDocument::root() const { return TomlTableReader(root_); }

}  // namespace dicamp::campaign
