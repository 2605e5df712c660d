// The physical ranges live in core (core/physical_ranges.hpp), next to the parameter
// descriptions that carry them; campaign's readers name them ranges::... as before.
#pragma once

#include "campaign/config/toml_reader.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::campaign {
namespace ranges = core::ranges;
}  // namespace dicamp::campaign
