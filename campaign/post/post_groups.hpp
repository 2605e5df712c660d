// Which chart of an envelope a case belongs to: its sea state and, with group_by, the levels of
// the named campaign axes (or its phase), so that a SHOL is drawn per sea state and aircraft
// configuration ("5, securing=free").
#pragma once

#include <string>
#include <vector>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {

// "phase,securing" -> {"phase", "securing"}; empty items are refused by the reader.
std::vector<std::string> split_group_by(const std::string& text);

// Each case's group label, in res.cases order: the sea state, then ", axis=level" per group_by
// axis ("-" where the axis does not apply to the case). InputError at the envelope's group_by
// line for an axis no case has.
std::vector<std::string> envelope_group_labels(const PostEnvelope& pe,
                                               const std::vector<CaseFacts>& cases);

}  // namespace dicamp::campaign
