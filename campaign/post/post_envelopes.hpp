// Post's envelopes and polars (post_envelopes.cpp): internal to campaign/post, used by run_post.
#pragma once

#include <vector>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {
class H5Reader;
}

namespace dicamp::campaign::post_detail {

// What the envelopes and polars need of one case, kept for the second pass.
struct CaseEnvelopeData {
  std::vector<double> polar_value;  // per polar
  std::vector<double> limit_value;  // per envelope: NaN = no result
  std::vector<bool> event_seen;     // per envelope
};

// The case's summary statistics and events for the charts; sets its ship-motion facts in `c`
// (and, from the first case, the polars' units in `res`).
CaseEnvelopeData envelope_data(const H5Reader& r, const PostConfig& cfg, CaseFacts& c,
                               PostResult& res);

// The polars and envelopes of all cases (env_data in res.cases order).
void polars_and_envelopes(const PostConfig& cfg, const std::vector<CaseEnvelopeData>& env_data,
                          PostResult& res);

}  // namespace dicamp::campaign::post_detail
