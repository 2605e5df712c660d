// The tables and figures of a post output set that the HTML report shows too
// (post_output.cpp writes them as files, report_html.cpp inlines them).
#pragma once

#include <cstddef>
#include <vector>

#include "campaign/post/post.hpp"
#include "campaign/post/post_table.hpp"

namespace dicamp::campaign::post_detail {

// damage.csv: damage, life and cycles per hotspot.
Table hotspot_table(const PostResult& r);
// The cases of largest design-life damage at hotspot h, largest first (ties in case order), at
// most n: the ranking of worst_cases.csv.
std::vector<std::size_t> worst_case_order(const PostResult& r, std::size_t h, int n);
// worst_cases.csv: per hotspot its n worst cases and their share of its damage.
Table worst_table(const PostResult& r, int n);
// Every SVG of the set, with its file name and caption.
std::vector<Figure> figures(const PostResult& r);

}  // namespace dicamp::campaign::post_detail
