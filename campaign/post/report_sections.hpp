// The sections of the HTML report beyond its tables and plots (report_sections.cpp): damage
// contributions, the worst cases' time series, the comparison. Each returns HTML text.
#pragma once

#include <string>

#include "campaign/post/post.hpp"
#include "campaign/post/post_table.hpp"

namespace dicamp::campaign::post_detail {

// Per hotspot, its damage by sea state, heading, speed, phase and the other axes (tables) and
// the heading x sea state share map.
std::string contributions_html(const PostResult& r, const PostConfig& cfg);

// Per hotspot, its cfg.worst_cases worst cases with the stored time series around the peak
// (a note where a case file has none).
std::string worst_series_html(const PostResult& r, const PostConfig& cfg);

// The comparison of this folder's post set (A) with other_dir's (B); notes where the post set
// of A was not made with this report's campaign or post config.
std::string compare_html(const PostResult& r, const PostConfig& cfg, const std::string& other_dir);

}  // namespace dicamp::campaign::post_detail
