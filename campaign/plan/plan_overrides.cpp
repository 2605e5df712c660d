#include "campaign/plan/plan_overrides.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "campaign/config/key_error.hpp"
#include "campaign/config/parameter_log.hpp"
#include "core/error.hpp"

namespace dicamp::campaign::plan_detail {

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string serialize(const toml::table& t) {
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::format_flags::none);
  return os.str();
}

int line_of(const toml::node& n, int fallback) {
  const auto l = static_cast<int>(n.source().begin.line);
  return l > 0 ? l : fallback;
}

[[noreturn]] void fail_at(const std::string& file, const Origin& o, std::string_view what) {
  throw InputError(file + ":" + std::to_string(o.line) + ": " + o.display + ": " +
                   std::string(what));
}

std::vector<PathPart> parse_path(const std::string& file, const Origin& o,
                                 std::string_view dotted) {
  std::vector<PathPart> parts;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    std::string_view part =
        dotted.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    PathPart p;
    if (const auto br = part.find('['); br != std::string_view::npos) {
      if (part.back() != ']') fail_at(file, o, "bad key path (expected name[index])");
      const auto idx = part.substr(br + 1, part.size() - br - 2);
      int v = -1;
      const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
      if (r.ec != std::errc{} || r.ptr != idx.data() + idx.size() || v < 0)
        fail_at(file, o, "bad array index in key path");
      p.index = v;
      part = part.substr(0, br);
    }
    if (part.empty()) fail_at(file, o, "empty element in key path");
    p.key = std::string(part);
    parts.push_back(std::move(p));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

void flatten(const toml::table& t, const std::string& prefix, const std::string& display_prefix,
             std::vector<std::tuple<std::string, std::string, const toml::node*>>& out) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const bool bare = std::all_of(k.str().begin(), k.str().end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    const std::string shown =
        display_prefix + "." + (bare ? std::string(k.str()) : quoted_text(k.str()));
    if (const auto* sub = node.as_table())
      flatten(*sub, key, shown, out);
    else
      out.emplace_back(key, shown, &node);
  }
}

Override make_override(const std::string& file, std::string target, std::string display, int line,
                       const toml::node* v, bool scale) {
  Override o;
  o.origin = {line, std::move(display)};
  o.scale = scale;
  std::string_view rest = target;
  if (rest.starts_with(kAircraftPrefix)) {
    o.file = 1;
    rest.remove_prefix(kAircraftPrefix.size());
  } else if (rest.starts_with(kShipPrefix)) {
    o.file = 2;
    rest.remove_prefix(kShipPrefix.size());
  } else {
    static constexpr std::array<std::string_view, 5> kTables{"case", "operation", "motion",
                                                             "solver", "output"};
    (void)kTables;  // further case-file tables (rotor, securing, aero) are accepted generically
    if (rest.starts_with("case.seed") || rest == "case.aircraft" || rest == "case.ship")
      fail_at(file, o.origin,
              "cannot be set by a level (the campaign derives case seeds, and "
              "aircraft/ship parameters are set through aircraft_file./ship_file.)");
    // The planner edits [case] itself (name, seed, files): its keys can be set, not the table.
    if (rest == "case")
      fail_at(file, o.origin,
              "cannot replace the [case] table (set its keys: case.duration_s, ...)");
  }
  o.parts = parse_path(file, o.origin, rest);
  o.key_text = std::string(target.substr(0, target.size() - rest.size()));
  for (std::size_t i = 0; i < o.parts.size(); ++i) {
    if (i) o.key_text += '.';
    o.key_text += toml_key_text(o.parts[i].key);
    o.key_text += element_text(o.parts[i].index);
  }
  o.target = std::move(target);
  if (scale) {
    if (!v || !(v->is_integer() || v->is_floating_point()))
      fail_at(file, o.origin, "a scale factor must be a number");
    o.factor = v->value<double>().value_or(1.0);
    if (!std::isfinite(o.factor)) fail_at(file, o.origin, "a scale factor must be finite");
  } else {
    o.value = v;
  }
  return o;
}

void apply_override(const std::string& file, toml::table& root, const Override& o) {
  // The refusals are check_override's, on the table as it is now (earlier overrides of the case
  // applied): past it every step below exists, or is a table a set creates.
  check_override(file, root, o);
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < o.parts.size(); ++i) {
    const PathPart& p = o.parts[i];
    toml::node* n = t->get(p.key);
    if (p.index >= 0) {
      t = n->as_array()->get(static_cast<std::size_t>(p.index))->as_table();
      continue;
    }
    if (!n) n = t->insert_or_assign(p.key, toml::table{}).first->second.as_table();
    t = n->as_table();
  }
  const PathPart& p = o.parts.back();
  if (p.index >= 0) {
    toml::array* a = t->get(p.key)->as_array();
    o.value->visit([&](auto&& v) { a->replace(a->cbegin() + p.index, v); });
  } else if (o.scale) {
    t->insert_or_assign(p.key, t->get(p.key)->value<double>().value_or(0.0) * o.factor);
  } else {
    o.value->visit([&](auto&& v) { t->insert_or_assign(p.key, v); });
  }
}

void check_override(const std::string& file, const toml::table& root, const Override& o) {
  const toml::table* t = &root;
  auto fail = [&](const std::string& what) { fail_at(file, o.origin, what); };
  for (std::size_t i = 0; i < o.parts.size(); ++i) {
    const PathPart& p = o.parts[i];
    const bool last = i + 1 == o.parts.size();
    const toml::node* n = t->get(p.key);
    if (p.index >= 0) {
      const toml::array* a = n ? n->as_array() : nullptr;
      if (!a)
        fail("'" + p.key + "' is not an array in the " +
             std::string(o.file == 1   ? "aircraft"
                         : o.file == 2 ? "ship"
                                       : "case") +
             " file");
      if (static_cast<std::size_t>(p.index) >= a->size())
        fail("index " + std::to_string(p.index) + " out of range ('" + p.key + "' has " +
             std::to_string(a->size()) + " entries)");
      if (last) {
        if (o.scale) fail("cannot scale one element (set it, or scale the whole key)");
        return;
      }
      t = a->get(static_cast<std::size_t>(p.index))->as_table();
      if (!t) fail("'" + p.key + "[" + std::to_string(p.index) + "]' is not a table");
      continue;
    }
    if (last) {
      if (o.scale) {
        if (!n) fail("cannot scale '" + o.target + "': not set in the template or file");
        if (!(n->is_integer() || n->is_floating_point()))
          fail("cannot scale '" + o.target + "': not a number");
      }
      return;
    }
    if (!n) {
      if (o.scale) fail("cannot scale '" + o.target + "': not set in the template or file");
      return;  // a set creates the tables from here on: nothing below can be refused
    }
    t = n->as_table();
    if (!t) fail("'" + p.key + "' is not a table");
  }
}

void add_to_overlay(TomlOverlay& overlay, const std::string& file, const Override& o) {
  OverlayOrigin origin{file, o.origin.line, o.origin.display};
  if (o.scale)
    overlay.scale(o.parts, o.factor, std::move(origin));
  else
    overlay.set(o.parts, *o.value, std::move(origin));
}

bool template_sets(const toml::table* tmpl, const Override& o) {
  if (o.file != 0) return false;
  const toml::node* n = tmpl;
  for (const PathPart& p : o.parts) {
    const toml::table* t = n ? n->as_table() : nullptr;
    n = t ? t->get(p.key) : nullptr;
    if (n && p.index >= 0) {
      const toml::array* a = n->as_array();
      n = a && static_cast<std::size_t>(p.index) < a->size()
              ? a->get(static_cast<std::size_t>(p.index))
              : nullptr;
    }
    if (!n) return false;
  }
  return true;
}

}  // namespace dicamp::campaign::plan_detail
