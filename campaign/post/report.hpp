// `dicamp report`: one self-contained HTML page from a post result (report_html.cpp): a summary
// (hotspots' damage, life and verdict, the limits' verdicts), the damage contributions by sea
// state, heading, speed and phase, the worst cases with their stored time series around the
// peak, every plot as inline SVG, an optional comparison with another post-processed campaign,
// and the inputs' provenance. No script, no external resource; tables wrap to the page.
#pragma once

#include <string>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {

struct ReportOptions {
  // Another post-processed campaign folder (or post set) to compare with: the section of
  // `dicamp compare <this folder> <compare_dir>`. "" none.
  std::string compare_dir;
  // When post ran, as the provenance states it ("" = now, UTC).
  std::string post_time;
};

// The window (s) around a worst case's peak where its file does not say peak_window_s (a case
// that stored its whole record): long enough for several wave periods and the deck events.
inline constexpr double kReportWindowS = 40.0;

std::string render_report(const PostResult& result, const PostConfig& config,
                          const ReportOptions& options = {});

}  // namespace dicamp::campaign
