#include "postproc/envelope.hpp"

#include <cmath>
#include <limits>

#include "postproc/validation.hpp"

namespace dicamp::postproc {
namespace {

// The cell of a heading and, with mirroring, of its mirror (the same cell at 0 and 180).
struct HeadingCells {
  int first;
  int second;  // == first when there is no distinct mirror cell
};

HeadingCells heading_cells(const HeadingGrid& g, double heading_deg) {
  const int direct = heading_index(g, heading_deg);
  return {direct, g.mirror ? heading_index(g, 360.0 - heading_deg) : direct};
}

}  // namespace

std::optional<std::string> validate(const HeadingGrid& g, std::string_view prefix) {
  const std::string name = field_name(prefix, "step_deg");
  if (!(g.step_deg > 0.0) || !(g.step_deg <= 360.0))
    return field_error(name, g.step_deg, "must be > 0 and <= 360");
  const double n = 360.0 / g.step_deg;
  if (std::abs(n - std::round(n)) > 1e-9 * n)
    return field_error(name, g.step_deg, "must divide 360");
  return std::nullopt;
}

int heading_count(const HeadingGrid& g) {
  return static_cast<int>(std::lround(360.0 / g.step_deg));
}

double grid_heading_deg(const HeadingGrid& g, int index) { return index * g.step_deg; }

int heading_index(const HeadingGrid& g, double heading_deg) {
  const int n = heading_count(g);
  const double wrapped = heading_deg - 360.0 * std::floor(heading_deg / 360.0);
  const long i = std::lround(wrapped / g.step_deg) % n;
  return static_cast<int>(i);
}

std::optional<std::string> validate(const SpeedGrid& g, std::string_view prefix) {
  if (!std::isfinite(g.min_kn))
    return field_error(field_name(prefix, "min_kn"), g.min_kn, "must be finite");
  if (!(g.step_kn > 0.0) || !std::isfinite(g.step_kn))
    return field_error(field_name(prefix, "step_kn"), g.step_kn, "must be > 0");
  if (g.n < 1) return field_error(field_name(prefix, "n"), g.n, "must be >= 1");
  return std::nullopt;
}

int speed_index(const SpeedGrid& g, double speed_kn) {
  const double t = std::round((speed_kn - g.min_kn) / g.step_kn);
  return t >= 0.0 && t < g.n ? static_cast<int>(t) : -1;  // NaN fails both tests
}

PolarGrid polar_peak_grid(std::span<const PeakRecord> records, int n_sea_states,
                          const HeadingGrid& headings) {
  PolarGrid grid;
  grid.headings = headings;
  grid.n_sea_states = n_sea_states;
  grid.n_headings = heading_count(headings);
  grid.peak.assign(
      static_cast<std::size_t>(n_sea_states) * static_cast<std::size_t>(grid.n_headings),
      std::numeric_limits<double>::quiet_NaN());
  for (const PeakRecord& r : records) {
    if (r.sea_state < 0 || r.sea_state >= n_sea_states || !std::isfinite(r.heading_deg) ||
        std::isnan(r.value)) {
      ++grid.ignored;
      continue;
    }
    const HeadingCells cells = heading_cells(headings, r.heading_deg);
    for (int h : {cells.first, cells.second}) {
      double& cell = grid.peak[static_cast<std::size_t>(r.sea_state) *
                                   static_cast<std::size_t>(grid.n_headings) +
                               static_cast<std::size_t>(h)];
      if (std::isnan(cell) || r.value > cell) cell = r.value;
    }
  }
  return grid;
}

LimitRecord limit_record(double heading_deg, double speed_kn, double value, double allowable) {
  return LimitRecord{heading_deg, speed_kn, value <= allowable};
}

OperatingEnvelope operating_envelope(std::span<const LimitRecord> records,
                                     const HeadingGrid& headings, const SpeedGrid& speeds) {
  OperatingEnvelope env;
  env.headings = headings;
  env.speeds = speeds;
  env.n_headings = heading_count(headings);
  env.cells.assign(static_cast<std::size_t>(env.n_headings) * static_cast<std::size_t>(speeds.n),
                   Verdict::unknown);
  for (const LimitRecord& r : records) {
    const int s = speed_index(speeds, r.speed_kn);
    if (s < 0 || !std::isfinite(r.heading_deg)) {
      ++env.ignored;
      continue;
    }
    const HeadingCells cells = heading_cells(headings, r.heading_deg);
    for (int h : {cells.first, cells.second}) {
      Verdict& cell = env.cells[static_cast<std::size_t>(h) * static_cast<std::size_t>(speeds.n) +
                                static_cast<std::size_t>(s)];
      if (!r.within_limit) {
        cell = Verdict::forbidden;
      } else if (cell == Verdict::unknown) {
        cell = Verdict::allowed;
      }
    }
  }
  return env;
}

MarginEnvelope margin_envelope(std::span<const MarginRecord> records, const HeadingGrid& headings,
                               const SpeedGrid& speeds) {
  MarginEnvelope env;
  env.headings = headings;
  env.speeds = speeds;
  env.n_headings = heading_count(headings);
  env.worst.assign(static_cast<std::size_t>(env.n_headings) * static_cast<std::size_t>(speeds.n),
                   std::numeric_limits<double>::quiet_NaN());
  for (const MarginRecord& r : records) {
    const int s = speed_index(speeds, r.speed_kn);
    if (s < 0 || !std::isfinite(r.heading_deg)) {
      ++env.ignored;
      continue;
    }
    const double m = std::isnan(r.margin) ? -std::numeric_limits<double>::infinity() : r.margin;
    const HeadingCells cells = heading_cells(headings, r.heading_deg);
    for (int h : {cells.first, cells.second}) {
      double& cell = env.worst[static_cast<std::size_t>(h) * static_cast<std::size_t>(speeds.n) +
                               static_cast<std::size_t>(s)];
      if (std::isnan(cell) || m < cell) cell = m;
    }
  }
  return env;
}

OperatingEnvelope verdicts_of(const MarginEnvelope& m) {
  OperatingEnvelope env;
  env.headings = m.headings;
  env.speeds = m.speeds;
  env.n_headings = m.n_headings;
  env.ignored = m.ignored;
  env.cells.reserve(m.worst.size());
  for (double w : m.worst)
    env.cells.push_back(std::isnan(w) ? Verdict::unknown
                        : w >= 0.0    ? Verdict::allowed
                                      : Verdict::forbidden);
  return env;
}

}  // namespace dicamp::postproc
