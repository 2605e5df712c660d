#include "campaign/post/post_contributions.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>

#include "core/number_text.hpp"

namespace dicamp::campaign {
namespace {

bool as_number(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end;
}

// Numeric order where both levels are numbers ("5" before "10"), else text order.
bool level_before(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  const bool na = as_number(a, x), nb = as_number(b, y);
  if (na && nb) return x < y;
  if (na != nb) return na;  // numbers first
  return a < b;
}

struct LevelOrder {
  bool operator()(const std::string& a, const std::string& b) const { return level_before(a, b); }
};

// The cases' damages at hotspot h summed per level of `key(case)`.
template <class Key>
FactorShares group(const PostResult& r, std::size_t h, double sum, const std::string& factor,
                   Key key) {
  std::map<std::string, DamageShare, LevelOrder> by;
  for (const CaseFacts& c : r.cases) {
    const std::string level = key(c);
    if (level.empty()) continue;
    DamageShare& d = by[level];
    d.level = level;
    d.damage += c.damage_life[h];
    ++d.cases;
  }
  FactorShares f{factor, {}};
  for (auto& [level, d] : by) {
    d.share = sum > 0 ? d.damage / sum : 0.0;
    f.levels.push_back(d);
  }
  return f;
}

// Heading and speed as the tables write them (ten significant digits).
std::string number_level(double v) { return core::significant_text(v, 10); }

// The axes of the cases' levels that the four fixed factors do not already show.
std::vector<std::string> other_axes(const PostResult& r) {
  static const std::set<std::string> shown{"sea_state", "heading", "speed", "phase", "phases"};
  std::vector<std::string> axes;
  for (const CaseFacts& c : r.cases)
    for (const auto& [axis, level] : split_levels(c.levels))
      if (!shown.count(axis) && std::find(axes.begin(), axes.end(), axis) == axes.end())
        axes.push_back(axis);
  return axes;
}

void heading_sea_grid(const PostResult& r, std::size_t h, HotspotContributions& hc) {
  std::set<std::string, LevelOrder> seas, heads;
  for (const CaseFacts& c : r.cases)
    seas.insert(c.sea_state), heads.insert(number_level(c.heading_deg));
  hc.sea_states.assign(seas.begin(), seas.end());
  hc.headings.assign(heads.begin(), heads.end());
  hc.grid_share.assign(hc.sea_states.size() * hc.headings.size(), 0.0);
  for (const CaseFacts& c : r.cases) {
    const auto s = static_cast<std::size_t>(
        std::find(hc.sea_states.begin(), hc.sea_states.end(), c.sea_state) - hc.sea_states.begin());
    const auto k = static_cast<std::size_t>(
        std::find(hc.headings.begin(), hc.headings.end(), number_level(c.heading_deg)) -
        hc.headings.begin());
    if (hc.case_sum > 0)
      hc.grid_share[s * hc.headings.size() + k] += c.damage_life[h] / hc.case_sum;
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> split_levels(const std::string& levels) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t from = 0;
  while (from < levels.size()) {
    const std::size_t comma = std::min(levels.find(',', from), levels.size());
    const std::string item = levels.substr(from, comma - from);
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos) out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    from = comma + 1;
  }
  return out;
}

std::vector<HotspotContributions> damage_contributions(const PostResult& r) {
  std::vector<HotspotContributions> out;
  const std::vector<std::string> axes = other_axes(r);
  for (std::size_t h = 0; h < r.hotspots.size(); ++h) {
    HotspotContributions hc;
    hc.hotspot = r.hotspots[h].name;
    for (const CaseFacts& c : r.cases) hc.case_sum += c.damage_life[h];
    const double sum = hc.case_sum;
    hc.factors.push_back(
        group(r, h, sum, "sea state", [](const CaseFacts& c) { return c.sea_state; }));
    hc.factors.push_back(group(r, h, sum, "heading (deg)",
                               [](const CaseFacts& c) { return number_level(c.heading_deg); }));
    hc.factors.push_back(group(r, h, sum, "ship speed (kn)",
                               [](const CaseFacts& c) { return number_level(c.speed_kn); }));
    hc.factors.push_back(group(r, h, sum, "phase", [](const CaseFacts& c) { return c.phases; }));
    for (const std::string& axis : axes)
      hc.factors.push_back(group(r, h, sum, axis, [&](const CaseFacts& c) {
        for (const auto& [a, level] : split_levels(c.levels))
          if (a == axis) return level;
        return std::string();
      }));
    heading_sea_grid(r, h, hc);
    out.push_back(std::move(hc));
  }
  return out;
}

}  // namespace dicamp::campaign
