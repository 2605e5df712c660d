// `dicamp compare A B`: two post-processed campaigns side by side (before and after a design
// change, two securing options): damage and life per hotspot with their ratio, the polar peaks
// per sea state and heading, and the envelope cells whose verdict changed. Read from each set's
// post.h5 with its seal checked, so a damaged or half-written set is refused by name, never
// compared.
#pragma once

#include <string>
#include <vector>

#include "campaign/post/post_table.hpp"

namespace dicamp::campaign {

// What a post set holds that a comparison reads (post.h5, README "Post-processing").
struct PostSummary {
  std::string file;  // the post.h5 read
  std::string campaign, campaign_hash, post_config_path;
  double design_life_years = 0.0;
  struct Hotspot {
    std::string name, channel;
    double damage_design_life = 0.0, life_years = 0.0;
  };
  std::vector<Hotspot> hotspots;
  struct Polar {
    std::string name, channel, unit;
    std::vector<double> heading_deg;
    std::vector<std::string> sea_state;
    std::vector<double> peak;  // sea state major: peak[s * headings + h]
  };
  std::vector<Polar> polars;
  struct Envelope {
    std::string name;
    std::vector<double> heading_deg, speed_kn;  // wind direction and speed for wind-over-deck
    std::vector<std::string> sea_state;
    std::vector<std::int64_t> verdict;  // [s][h][v]: 0 unknown, 1 allowed, 2 forbidden
  };
  std::vector<Envelope> envelopes;
};

// `dir` is a campaign folder (its post/post.h5) or a post set folder (post.h5). InputError
// naming the folder when there is none; RunError naming the file when its seal fails.
PostSummary read_post_summary(const std::string& dir);

struct Comparison {
  post_detail::Table damage;  // hotspot, damage and life in A and B, ratio B / A
  std::vector<std::pair<std::string, post_detail::Table>> polars;     // name, table
  std::vector<std::pair<std::string, post_detail::Table>> envelopes;  // changed cells only
  std::vector<std::string> notes;  // what could not be compared, by name, and why
};

Comparison compare_posts(const PostSummary& a, const PostSummary& b);

// One self-contained HTML page (compare.html) holding comparison_section.
std::string comparison_html(const PostSummary& a, const PostSummary& b, const Comparison& c);

// The comparison as one <section id="compare"> (tables, the polars of A and B overlaid, notes),
// for compare.html and `dicamp report --compare`; `preamble` (HTML) follows its heading.
std::string comparison_section(const PostSummary& a, const PostSummary& b, const Comparison& c,
                               const std::string& preamble = "");

// Writes compare_damage.csv, compare_polar_<name>.csv, compare_envelope_<name>.csv and
// compare.html into `out_dir` (created); returns the paths written.
std::vector<std::string> write_comparison(const std::string& out_dir, const PostSummary& a,
                                          const PostSummary& b, const Comparison& c);

}  // namespace dicamp::campaign
