// post.h5 of a post set (written by write_post_outputs, campaign/post/post_output.cpp).
#pragma once

#include <string>

#include "campaign/post/post.hpp"

namespace dicamp::campaign {

// Writes post.h5 at h5path atomically (a kill leaves no partial file).
void write_post_h5(const std::string& h5path, const PostResult& r, const PostConfig& cfg);

}  // namespace dicamp::campaign
