// Where a hotspot's design-life damage comes from: its cases' damages (CaseFacts::damage_life,
// the terms post summed into the hotspot's total) grouped by sea state, heading, ship speed,
// phase and the campaign's other axes, and as a heading x sea state grid, for the report.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {

struct DamageShare {
  std::string level;
  double damage = 0.0;  // sum of its cases' design-life damage
  double share = 0.0;   // of the sum over all cases (0 when that is 0)
  std::size_t cases = 0;
};

struct FactorShares {
  std::string factor;               // "sea state", "heading (deg)", ... or an axis name
  std::vector<DamageShare> levels;  // sorted: numerically where every level is a number
};

struct HotspotContributions {
  std::string hotspot;
  // The sum of its cases' design-life damages: the hotspot's total for Miner's original rule
  // (post summed the same terms); for the consistent rule, whose total is not a sum over cases,
  // the shares are of this sum of the cases' original-rule damages.
  double case_sum = 0.0;
  std::vector<FactorShares> factors;
  // The heading x sea state grid: share[s * headings.size() + h] of case_sum.
  std::vector<std::string> sea_states, headings;
  std::vector<double> grid_share;
};

// One entry per hotspot of r, in its order.
std::vector<HotspotContributions> damage_contributions(const PostResult& r);

// "axis=level,axis=level" (CaseFacts::levels) as pairs.
std::vector<std::pair<std::string, std::string>> split_levels(const std::string& levels);

}  // namespace dicamp::campaign
