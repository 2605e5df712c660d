// The result files post reads (post.cpp reads them; post_cases.cpp finds and checks them).
#pragma once

#include <string>
#include <vector>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {

struct CaseFile {
  std::string id, file;
  double weight = 0.0, exposure_s_per_cycle = 0.0;  // the plan's (with a store)
};

// The finished cases of `dir` (and opt.more_dirs): with a store, the campaign's done rows whose
// files verify (size, checksum); without, every cases/**/*.h5 whose seal holds. Fills the
// counts of `res` (total, failed, pending, excluded, weights, the campaign and its exposure).
std::vector<CaseFile> list_cases(const std::string& dir, const PostOptions& opt, PostResult& res);

}  // namespace dicamp::campaign
