// Message building shared by the postproc validate() functions. Messages follow STYLE.md 8:
// "field = value: rule"; the I/O layer prefixes file and line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace dicamp::postproc {

// Shortest text that reads back to the same double, so the user sees exactly the rejected value
// ("3e+08", "0.1", "-1"): core::number_text's convention (core/number_text.hpp), which postproc
// may not include.
std::string number_text(double value);

// "prefix.field" (or "field" when prefix is empty).
std::string field_name(std::string_view prefix, std::string_view field);

// "prefix.field[i]".
std::string indexed_name(std::string_view prefix, std::string_view field, std::size_t i);

// "name = value: rule".
std::string field_error(std::string_view name, double value, std::string_view rule);

}  // namespace dicamp::postproc
