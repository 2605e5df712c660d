#include "campaign/post/post_groups.hpp"

#include <set>
#include <sstream>
#include <utility>

#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

// "axis=level,axis=level" (CaseFacts::levels) as pairs.
std::vector<std::pair<std::string, std::string>> parse_levels(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos) out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

}  // namespace

std::vector<std::string> split_group_by(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  if (!text.empty() && text.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::string> envelope_group_labels(const PostEnvelope& pe,
                                               const std::vector<CaseFacts>& cases) {
  std::vector<std::string> labels;
  std::set<std::string> axes_seen;
  std::vector<bool> found(pe.group_by.size(), false);
  for (const CaseFacts& c : cases) {
    std::string label = c.sea_state;
    const auto levels = parse_levels(c.levels);
    for (const auto& [axis, level] : levels) axes_seen.insert(axis);
    for (std::size_t k = 0; k < pe.group_by.size(); ++k) {
      const std::string& axis = pe.group_by[k];
      std::string value = "-";
      if (axis == "phase") {
        value = c.phases;
        found[k] = true;
      }
      for (const auto& [a, level] : levels)
        if (a == axis) value = level, found[k] = true;
      label += ", " + axis + "=" + value;
    }
    labels.push_back(std::move(label));
  }
  for (std::size_t k = 0; k < pe.group_by.size(); ++k)
    if (!found[k] && !cases.empty()) {
      std::string names;
      for (const auto& a : axes_seen) names += (names.empty() ? "" : ", ") + a;
      throw InputError(pe.group_by_where + " = \"" + pe.group_by[k] +
                       "\": no campaign axis of that name (the cases' axes: " +
                       (names.empty() ? "none" : names) + "; or phase)");
    }
  return labels;
}

}  // namespace dicamp::campaign
