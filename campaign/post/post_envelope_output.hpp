// The tables and charts of post's envelopes (heading x speed or wind over the deck; verdicts
// and, when asked, worst margins), for write_post_outputs and render_report.
#pragma once

#include <vector>

#include "campaign/post/post.hpp"
#include "campaign/post/post_table.hpp"

namespace dicamp::campaign::post_detail {

// envelope_<name>.csv: one row per (sea state, direction, speed) cell; heading_deg/speed_kn or
// wind_dir_deg/wind_speed_kn, the verdict, and worst_margin when the envelope has margins.
Table envelope_table(const EnvelopeResult& e);

// Per sea state shol_<name>_<sea state>.svg (verdicts) and, with margins,
// margin_<name>_<sea state>.svg.
std::vector<Figure> envelope_figures(const EnvelopeResult& e);

// The report's statement of an envelope's deck-motion limits ("" when it has none): the
// static limits per relative wind speed (the smallest over the directions, with the mode), and
// per sea state the cases' largest ship roll and pitch peaks against the calm limits.
std::string deck_limits_html(const EnvelopeResult& e);

}  // namespace dicamp::campaign::post_detail
