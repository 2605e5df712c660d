#include "campaign/io/motion_io.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "campaign/config/physical_ranges.hpp"
#include "campaign/io/csv_io.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/types.hpp"

namespace dicamp::campaign {
namespace {

[[noreturn]] void fail_row(const CsvTable& t, std::size_t row, std::string_view column,
                           double value, std::string_view rule) {
  throw InputError(t.path + ":" + std::to_string(t.row_line[row]) + ": column '" +
                   std::string(column) + "' = " + core::number_text(value) + ": " +
                   std::string(rule));
}

// Errors of the table as a whole name its header line.
[[noreturn]] void fail_header(const CsvTable& t, std::string_view what) {
  std::ostringstream os;
  os << t.path << ":" << t.header_line << ": " << what;
  throw InputError(os.str());
}

// Finds `<stem>_<unit>` among the accepted units; returns the column and the factor to SI.
struct UnitColumn {
  int index = -1;
  double to_si = 1.0;
  std::string name;
};
UnitColumn find_with_unit(const CsvTable& t, const std::string& stem,
                          std::initializer_list<std::pair<const char*, double>> units,
                          bool required) {
  for (const auto& [u, f] : units) {
    const std::string name = stem + "_" + u;
    if (int c = t.column(name); c >= 0) return {c, f, name};
  }
  if (required) {
    std::string valid;
    for (const auto& [u, f] : units) valid += (valid.empty() ? "" : " or ") + stem + "_" + u;
    fail_header(t, "missing column " + valid + " (units go in the column name)");
  }
  return {};
}

constexpr double kDeg = dicamp::core::kPi / 180.0;

// `rule` (in the unit whose factor to SI is `unit_si`) for a column whose factor is `to_si`.
Rule in_column_unit(const Rule& rule, double unit_si, double to_si) {
  Rule r = rule;
  if (r.min) r.min = *r.min * unit_si / to_si;
  if (r.max) r.max = *r.max * unit_si / to_si;
  return r;
}

void check_range(const CsvTable& t, std::size_t r, const UnitColumn& c, const Rule& rule) {
  const double v = t.rows[r][static_cast<std::size_t>(c.index)];
  if (!rule.allows(v)) fail_row(t, r, c.name, v, rule.describe());
}

// The columns of an RAO CSV (motion_io.hpp): omega, heading, optional speed, and per
// degree of freedom its amplitude and phase.
struct RaoColumns {
  UnitColumn w, h, s;
  std::array<UnitColumn, 6> amp, ph;
};

RaoColumns find_rao_columns(const CsvTable& t) {
  RaoColumns c;
  c.w = find_with_unit(t, "omega", {{"rad_s", 1.0}}, true);
  c.h = find_with_unit(t, "heading", {{"deg", kDeg}}, true);
  c.s = find_with_unit(t, "speed", {{"kn", core::kKnot}, {"m_s", 1.0}}, false);
  for (int d = 0; d < 6; ++d) {
    const std::string dof = core::kDofNames[d];
    c.amp[d] =
        d < 3 ? find_with_unit(t, dof + "_amp", {{"m_per_m", 1.0}}, true)
              : find_with_unit(t, dof + "_amp", {{"deg_per_m", kDeg}, {"rad_per_m", 1.0}}, true);
    c.ph[d] = find_with_unit(t, dof + "_phase", {{"deg", kDeg}, {"rad", 1.0}}, true);
  }
  return c;
}

// Rows grouped by (speed, heading); omega strictly increasing within a group.
using RaoGroups = std::map<std::pair<double, double>, std::vector<std::size_t>>;

RaoGroups group_rao_rows(const CsvTable& t, const RaoColumns& c) {
  const UnitColumn &w = c.w, &h = c.h, &s = c.s;
  const auto& amp = c.amp;
  const auto& ph = c.ph;
  RaoGroups groups;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    const double omega = row[w.index];
    const double heading = row[h.index] * h.to_si;
    const double speed = s.index >= 0 ? row[s.index] * s.to_si : 0.0;
    check_range(t, r, w, ranges::rao_omega_rad_s());
    if (heading < 0 || heading > core::kPi + 1e-12)
      fail_row(t, r, h.name, row[h.index], "must be in [0, 180] (port side follows by symmetry)");
    if (s.index >= 0)
      check_range(t, r, s, in_column_unit(ranges::rao_speed_kn(), core::kKnot, s.to_si));
    for (int d = 0; d < 6; ++d) {
      check_range(t, r, amp[d],
                  d < 3 ? ranges::rao_translation_m_per_m()
                        : in_column_unit(ranges::rao_rotation_deg_per_m(), kDeg, amp[d].to_si));
      check_range(t, r, ph[d], in_column_unit(ranges::rao_phase_deg(), kDeg, ph[d].to_si));
    }
    auto& g = groups[{speed, heading}];
    if (!g.empty() && !(omega > t.rows[g.back()][w.index]))
      fail_row(t, r, w.name, omega,
               "frequencies must increase within each heading (previous row of this heading has " +
                   std::to_string(t.rows[g.back()][w.index]) + ")");
    g.push_back(r);
  }
  return groups;
}

// The table's axes (sorted speeds and headings, the first group's frequencies) and values; the
// groups must form a full grid with the same frequencies.
core::RaoTable fill_rao_table(const CsvTable& t, const RaoColumns& c, const RaoGroups& groups) {
  const UnitColumn& w = c.w;
  const auto& amp = c.amp;
  const auto& ph = c.ph;
  core::RaoTable tab;
  for (const auto& [key, rows] : groups) {
    if (std::find(tab.speed.begin(), tab.speed.end(), key.first) == tab.speed.end())
      tab.speed.push_back(key.first);
    if (std::find(tab.heading.begin(), tab.heading.end(), key.second) == tab.heading.end())
      tab.heading.push_back(key.second);
  }
  std::sort(tab.speed.begin(), tab.speed.end());
  std::sort(tab.heading.begin(), tab.heading.end());
  const auto& first_rows = groups.begin()->second;
  for (std::size_t r : first_rows) tab.omega.push_back(t.rows[r][w.index]);
  tab.values.resize(tab.speed.size() * tab.heading.size() * tab.omega.size() * 6);
  for (std::size_t is = 0; is < tab.speed.size(); ++is) {
    for (std::size_t ih = 0; ih < tab.heading.size(); ++ih) {
      const auto it = groups.find({tab.speed[is], tab.heading[ih]});
      const std::size_t last_row = t.rows.size() - 1;
      if (it == groups.end()) {
        // Converted back from SI: six significant digits give the user's value back.
        throw InputError(
            t.path + ":" + std::to_string(t.row_line[last_row]) + ": no rows for speed " +
            core::significant_text(core::ms2knots(tab.speed[is]), 6) + " kn, heading " +
            core::significant_text(core::rad2deg(tab.heading[ih]), 6) +
            " deg: the table must be a full grid of speed x heading x omega");
      }
      const auto& rows = it->second;
      for (std::size_t k = 0; k < std::max(rows.size(), tab.omega.size()); ++k) {
        if (k >= rows.size() || k >= tab.omega.size() || t.rows[rows[k]][w.index] != tab.omega[k]) {
          const std::size_t r = k < rows.size() ? rows[k] : rows.back();
          fail_row(t, r, w.name, t.rows[r][w.index],
                   "every heading and speed must list the same frequencies as the first group");
        }
        for (int d = 0; d < 6; ++d) {
          const auto& row = t.rows[rows[k]];
          tab.at(is, ih, k, d) =
              std::polar(row[amp[d].index] * amp[d].to_si, row[ph[d].index] * ph[d].to_si);
        }
      }
    }
  }
  tab.starboard_only = true;
  return tab;
}

}  // namespace

core::RaoTable read_rao_csv(const std::string& path) {
  const CsvTable t = read_numeric_csv(path);
  const RaoColumns c = find_rao_columns(t);
  if (t.rows.empty()) fail_header(t, "no data rows");
  const RaoGroups groups = group_rao_rows(t, c);
  core::RaoTable tab = fill_rao_table(t, c, groups);
  if (auto e = core::validate(tab)) throw InputError(path + ": " + *e);
  return tab;
}

core::MeasuredMotion read_motion_csv(const std::string& path) {
  const CsvTable t = read_numeric_csv(path);
  const UnitColumn time = find_with_unit(t, "time", {{"s", 1.0}}, true);
  std::array<UnitColumn, 6> cols;
  for (int d = 0; d < 6; ++d) {
    const std::string dof = core::kDofNames[d];
    cols[d] = d < 3 ? find_with_unit(t, dof, {{"m", 1.0}}, true)
                    : find_with_unit(t, dof, {{"deg", kDeg}, {"rad", 1.0}}, true);
  }
  const UnitColumn wave = find_with_unit(t, "wave", {{"m", 1.0}}, false);
  if (t.rows.size() < 4) fail_header(t, "a motion record needs at least 4 rows");
  core::MeasuredMotion m;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    if (!m.t.empty() && !(row[time.index] > m.t.back()))
      fail_row(t, r, time.name, row[time.index], "times must increase");
    m.t.push_back(row[time.index]);
    for (int d = 0; d < 6; ++d) m.dofs[d].push_back(row[cols[d].index] * cols[d].to_si);
    if (wave.index >= 0) m.wave.push_back(row[wave.index]);
  }
  // The evaluator (core/ship_motion.hpp) numbers its nodes t / h with h the median time step,
  // as 64-bit integers whose times must stay exact in a double: times more than 2^52 steps from
  // t = 0 would overflow the index (they come from a wrong time unit or a corrupt row).
  std::vector<double> steps(m.t.size() - 1);
  for (std::size_t i = 0; i + 1 < m.t.size(); ++i) steps[i] = m.t[i + 1] - m.t[i];
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double h = steps[steps.size() / 2];
  constexpr double kMaxSteps = 4503599627370496.0;  // 2^52
  for (const std::size_t r : {std::size_t{0}, m.t.size() - 1}) {
    if (std::abs(m.t[r]) / h <= kMaxSteps) continue;
    fail_row(t, r, time.name, m.t[r],
             "more than 2^52 median time steps (" + core::significant_text(h, 6) +
                 " s) from t = 0: the motion evaluator cannot index it (times in seconds?)");
  }
  return m;
}

}  // namespace dicamp::campaign
