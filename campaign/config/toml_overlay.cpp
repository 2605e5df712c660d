#include "campaign/config/toml_overlay.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "campaign/config/key_error.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

[[noreturn]] void fail_at(const OverlayOrigin& o, const std::string& what) {
  throw InputError(o.file + ":" + std::to_string(o.line) + ": " + o.display + ": " + what);
}

// A node as text that reads back to the same value (toml++ writes doubles round-trip exact).
std::string exact_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

}  // namespace

TomlOverlay::Entry& TomlOverlay::entry(const std::vector<KeyPart>& path,
                                       const OverlayOrigin& origin, int& element) {
  if (path.empty()) fail_at(origin, "empty key path");
  std::string dotted;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool last = i + 1 == path.size();
    const std::string parent = dotted;
    if (i) dotted += '.';
    dotted += toml_key_text(path[i].key);
    // A table the reader must find even where the document has none: each whole key before
    // the last, where it names a table (not an array: an element of one must exist).
    if (!last && path[i].index < 0) {
      tables_.try_emplace(dotted, Table{parent, path[i].key, origin, {}});
    }
    if (!last) dotted += element_text(path[i].index);
  }
  element = path.back().index;
  auto [it, fresh] = entries_.try_emplace(dotted);
  if (fresh) {
    std::string parent = dotted.substr(0, dotted.size() - toml_key_text(path.back().key).size());
    if (!parent.empty()) parent.pop_back();  // the '.'
    it->second.parent = std::move(parent);
    it->second.leaf = path.back().key;
  }
  return it->second;
}

void TomlOverlay::set(const std::vector<KeyPart>& path, const toml::node& value,
                      OverlayOrigin origin) {
  int element = -1;
  Entry& e = entry(path, origin, element);
  if (element >= 0) {
    e.elements.insert_or_assign(element, std::pair{&value, std::move(origin)});
    return;
  }
  e.value = &value;
  e.origin = std::move(origin);
}

void TomlOverlay::set_owned(const std::vector<KeyPart>& path, std::unique_ptr<toml::node> value,
                            OverlayOrigin origin) {
  const toml::node& v = *value;
  owned_.push_back(std::move(value));
  set(path, v, std::move(origin));
}

void TomlOverlay::scale(const std::vector<KeyPart>& path, double factor, OverlayOrigin origin) {
  int element = -1;
  Entry& e = entry(path, origin, element);
  if (element >= 0) fail_at(origin, "cannot scale one element (set it, or scale the whole key)");
  e.factor = factor;
  e.origin = std::move(origin);
}

std::string TomlOverlay::signature() const {
  std::string s;
  for (const auto& [key, e] : entries_) {
    s += key;
    if (e.value) s += " = " + exact_text(*e.value);
    if (e.factor) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " *= %.17g", *e.factor);
      s += buf;
    }
    for (const auto& [i, v] : e.elements) s += element_text(i) + " = " + exact_text(*v.first);
    s += '\n';
  }
  return s;
}

const toml::node* TomlOverlay::resolve(const std::string& dotted, const toml::node* base) const {
  const auto it = entries_.find(dotted);
  if (it == entries_.end()) {
    if (base != nullptr) return base;
    const auto t = tables_.find(dotted);
    if (t == tables_.end()) return nullptr;
    if (!t->second.made) t->second.made.emplace();
    return &*t->second.made;
  }
  const Entry& e = it->second;
  if (e.factor) {
    if (!e.made) {
      if (base == nullptr)
        fail_at(e.origin, "cannot scale '" + dotted + "': not set in the template or file");
      if (!(base->is_integer() || base->is_floating_point()))
        fail_at(e.origin, "cannot scale '" + dotted + "': not a number");
      // The arithmetic of a scale written into the file: the value as a double, times the
      // factor, once.
      e.made =
          std::make_unique<toml::value<double>>(base->value<double>().value_or(0.0) * *e.factor);
    }
    return e.made.get();
  }
  if (e.elements.empty()) return e.value;
  if (!e.made) {
    const toml::node* whole = e.value ? e.value : base;
    const toml::array* a = whole ? whole->as_array() : nullptr;
    const OverlayOrigin& first = e.elements.begin()->second.second;
    if (a == nullptr) fail_at(first, "'" + e.leaf + "' is not an array");
    auto copy = std::make_unique<toml::array>(*a);
    for (std::size_t i = 0; i < a->size(); ++i)
      copied_lines_[copy->get(i)] = static_cast<int>(a->get(i)->source().begin.line);
    for (const auto& [i, v] : e.elements) {
      if (i >= static_cast<int>(copy->size()))
        fail_at(v.second, "index " + std::to_string(i) + " out of range ('" + e.leaf + "' has " +
                              std::to_string(copy->size()) + " entries)");
      v.first->visit([&](auto&& x) { copy->replace(copy->cbegin() + i, x); });
    }
    e.made = std::move(copy);
  }
  return e.made.get();
}

const OverlayOrigin* TomlOverlay::created_table(const std::string& dotted) const {
  const auto it = tables_.find(dotted);
  return it != tables_.end() && it->second.made ? &it->second.origin : nullptr;
}

int TomlOverlay::document_line(const toml::node& element) const {
  const auto it = copied_lines_.find(&element);
  return it == copied_lines_.end() ? 0 : it->second;
}

TomlOverlay::Within TomlOverlay::origin_of(const std::string& dotted, int& element) const {
  if (const auto it = entries_.find(dotted); it != entries_.end()) {
    const Entry& e = it->second;
    if (element >= 0)
      if (const auto el = e.elements.find(element); el != e.elements.end()) {
        element = -1;
        return {&el->second.second, {}};
      }
    if (e.value || e.factor) return {&e.origin, {}};
  }
  // A value inside one the overlay set: the longest key above it that is an overlay value, or
  // an element of one ("lashing[1]" of "lashing[1].deck_m").
  for (std::size_t p = dotted.size(); p-- > 0;) {
    if (dotted[p] != '.' && dotted[p] != '[') continue;
    const auto it = entries_.find(std::string_view(dotted).substr(0, p));
    if (it == entries_.end()) continue;
    const Entry& e = it->second;
    if (dotted[p] == '[') {
      const std::size_t close = dotted.find(']', p);
      int i = -1;
      if (close != std::string::npos) {
        const auto r = std::from_chars(dotted.data() + p + 1, dotted.data() + close, i);
        if (r.ec != std::errc{}) i = -1;
      }
      if (const auto el = e.elements.find(i); i >= 0 && el != e.elements.end())
        return {&el->second.second, dotted.substr(close + 1)};
    }
    if (e.value) return {&e.origin, dotted.substr(p)};
  }
  return {};
}

std::vector<TomlOverlay::Added> TomlOverlay::added_under(const std::string& prefix) const {
  std::vector<Added> out;
  for (const auto& [key, e] : entries_)
    if (e.parent == prefix && (e.value || e.factor))
      out.push_back({e.leaf, &e.origin, e.origin.line});
  for (const auto& [key, t] : tables_)
    if (t.parent == prefix) out.push_back({t.leaf, &t.origin, t.origin.line});
  return out;
}

}  // namespace dicamp::campaign
