// The one way a double becomes text, in three named styles. Every message, name, table and
// attribute that prints a number uses one of them (postproc, which may not include core, has
// the same number_text in postproc/validation.hpp; the CLI's column-aligned console tables keep
// printf, whose field widths are the point there).
//
// The default is number_text: the shortest text that reads back to the same double
// (std::to_chars), e.g. "0.1", "-1", "3e+08", "1e-05", "inf". It is what a user sees in an
// error ("stroke_max_m = -0.1: must be > 0") and what the data that is read back is written
// with (CSV, axis level names). The exponent keeps std::to_chars' "e+08" spelling: the level
// names and CSV columns written so far use it, and they are data (post tables, case records).
//
// The two other styles exist only where a fixed look is the point, never to round-trip:
//   significant_text(v, n): n significant digits, printf's %.<n>g ("0.3333", "1e+05"): human
//     tables and chart labels, and the %.17g texts already stored in result files;
//   fixed_text(v, n): n decimals, printf's %.<n>f ("12.50"): SVG coordinates and durations.
// significant9_chars writes significant_text(v, 9)'s text into a caller's buffer, about 3x as
// fast as std::to_chars' shortest form (the per-cycle rainflow table's bottleneck):
// 9 significant digits read back within 5e-9 relative and round-trip every float exactly.
// NaN prints as "nan" in every style (its sign means nothing); infinities as "inf", "-inf".
// All three are locale-independent (std::to_chars), unlike printf and iostreams.
#pragma once

#include <cstddef>
#include <string>

namespace dicamp::core {

std::string number_text(double value);

// `digits` in [1, 17] (more adds nothing a double holds).
std::string significant_text(double value, int digits);

// `decimals` in [0, 17].
std::string fixed_text(double value, int decimals);

// Room significant9_chars may use ("-1.23456789e-308" is 16 characters).
inline constexpr std::size_t kSignificant9Max = 24;

// The text of significant_text(value, 9) (the same characters, value for value) at `first`,
// which must have kSignificant9Max characters of room; returns the end. Values of magnitude
// about 1e-14 to 1e30 take a fast path of one exact scaling by a power of ten; the rest, and values
// whose 10th digit is too close to a rounding tie for that scaling to decide, std::to_chars.
char* significant9_chars(char* first, double value);

// significant9_chars(x), x_end, significant9_chars(y), y_end at `first` (2 kSignificant9Max + 2
// characters of room), two values at a time in SSE2 where the machine has it: the per-cycle
// table's four values a row in two thirds of the time of four calls.
char* significant9_pair(char* first, double x, double y, char x_end, char y_end);

}  // namespace dicamp::core
