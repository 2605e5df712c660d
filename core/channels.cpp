#include "core/channels.hpp"

namespace dicamp::core {

bool glob_match(std::string_view p, std::string_view s) {
  // Iterative matcher with single-star backtracking: linear for the patterns users write.
  std::size_t pi = 0, si = 0, star = std::string_view::npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == s[si])) {
      ++pi;
      ++si;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

int ChannelRegistry::add(std::string name, std::string unit) {
  channels_.push_back({std::move(name), std::move(unit)});
  return size() - 1;
}

int ChannelRegistry::find(std::string_view name) const {
  for (int i = 0; i < size(); ++i)
    if (channels_[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

std::vector<int> ChannelRegistry::select(std::string_view patterns) const {
  std::vector<int> out;
  std::vector<std::string_view> pats;
  std::size_t start = 0;
  while (start <= patterns.size()) {
    const std::size_t comma = patterns.find(',', start);
    std::string_view p = patterns.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!p.empty() && p.front() == ' ') p.remove_prefix(1);
    while (!p.empty() && p.back() == ' ') p.remove_suffix(1);
    if (!p.empty()) pats.push_back(p);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (int i = 0; i < size(); ++i) {
    bool hit = pats.empty();
    for (auto p : pats) hit = hit || glob_match(p, channels_[static_cast<std::size_t>(i)].name);
    if (hit) out.push_back(i);
  }
  return out;
}

}  // namespace dicamp::core
