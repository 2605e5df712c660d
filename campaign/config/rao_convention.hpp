// The conversion of solver RAOs (WAMIT, Capytaine: x forward, y to port, z up, wave direction
// = where the waves travel to) into dicamp's RaoTable, shared by the format readers
// (rao_wamit.cpp, rao_capytaine.cpp); its derivation is at the top of rao_convention.cpp.
// Internal to campaign/config: rao_formats.hpp is the interface.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/rao.hpp"
#include "core/types.hpp"

namespace dicamp::campaign::rao_detail {

// Wraps to [0, period): headings of 359.9999999999 deg from round-off would read as port seas.
double wrap_angle(double a, double period);
double dicamp_heading_deg(double beta_deg);
double dicamp_heading_rad(double beta_rad);

// A solver's value of degree of freedom `dof` (0..5: surge .. yaw) in dicamp's axes.
core::Complex to_dicamp(core::Complex solver_value, int dof);

// An axis of the table: sorted values and, for each, the index it had in the file.
struct Axis {
  std::vector<double> values;
  std::vector<std::size_t> source;
};
Axis sorted_axis(const std::vector<double>& v);
// The file indices of the first pair of equal values, if any.
std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(const Axis& a);

core::RaoTable empty_table(const Axis& omega, const Axis& heading, double speed_kn);
void check_valid(const core::RaoTable& t, const std::string& path);
void check_speed(double speed_kn, const std::string& path);

}  // namespace dicamp::campaign::rao_detail
