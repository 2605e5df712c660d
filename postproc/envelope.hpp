// Envelopes over the campaign's cases: a polar grid of peak values against heading for each sea
// state (securing-load polar plots), and a SHOL-style operating envelope over heading and speed
// (allowed / forbidden / unknown). Pure algorithms over per-case records.
//
// Headings are in degrees, wrapped into [0, 360), and snapped to the nearest grid heading
// (half-way headings go to the larger one). With `mirror` (default) every record also stands
// for its port/starboard mirror 360 - h, so cases run over 0-180 fill the 0-360 grid; 0 and 180
// are their own mirrors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dicamp::postproc {

struct HeadingGrid {
  double step_deg = 15.0;  // must divide 360
  bool mirror = true;
};

std::optional<std::string> validate(const HeadingGrid& g, std::string_view prefix = "headings");
int heading_count(const HeadingGrid& g);
double grid_heading_deg(const HeadingGrid& g, int index);  // index * step
int heading_index(const HeadingGrid& g, double heading_deg);

// Ship speeds min_kn + i * step_kn, i < n; records snap to the nearest, and records more than
// half a step beyond either end are outside the grid.
struct SpeedGrid {
  double min_kn = 0.0;
  double step_kn = 5.0;
  int n = 7;  // 0-30 kn in 5 kn steps, as in the reference campaign (paper 002, Table 4)
};

std::optional<std::string> validate(const SpeedGrid& g, std::string_view prefix = "speeds");
int speed_index(const SpeedGrid& g, double speed_kn);  // -1 when outside the grid

// ---- polar grid of peaks ---------------------------------------------------------------------

struct PeakRecord {
  int sea_state = 0;  // index into the campaign's sea states (or Hs levels)
  double heading_deg = 0.0;
  double speed_kn = 0.0;
  double value = 0.0;  // the case's peak (e.g. maximum radial securing load)
};

struct PolarGrid {
  HeadingGrid headings;
  int n_sea_states = 0;
  int n_headings = 0;
  std::vector<double> peak;  // [sea_state * n_headings + heading]; NaN where no case fell
  std::size_t ignored =
      0;  // records with an unknown sea state, a non-finite heading or a NaN value

  double at(int sea_state, int heading) const {
    return peak[static_cast<std::size_t>(sea_state) * static_cast<std::size_t>(n_headings) +
                static_cast<std::size_t>(heading)];
  }
};

// The maximum over all cases (all speeds, weights, ...) in each (sea state, heading) cell.
// The grid must be valid.
PolarGrid polar_peak_grid(std::span<const PeakRecord> records, int n_sea_states,
                          const HeadingGrid& headings);

// ---- operating envelope ----------------------------------------------------------------------

enum class Verdict : std::uint8_t { unknown, allowed, forbidden };

struct LimitRecord {
  double heading_deg = 0.0;
  double speed_kn = 0.0;
  bool within_limit = false;  // the case met every limit (load <= allowable, no slide, ...)
};

// within_limit = value <= allowable. A NaN value (a case without a result) is not within the
// limit: the cell is forbidden rather than silently allowed.
LimitRecord limit_record(double heading_deg, double speed_kn, double value, double allowable);

struct OperatingEnvelope {
  HeadingGrid headings;
  SpeedGrid speeds;
  int n_headings = 0;
  std::vector<Verdict> cells;  // [heading * speeds.n + speed]
  std::size_t ignored = 0;     // records off the speed grid or with a non-finite heading

  Verdict at(int heading, int speed) const {
    return cells[static_cast<std::size_t>(heading) * static_cast<std::size_t>(speeds.n) +
                 static_cast<std::size_t>(speed)];
  }
};

// A cell is forbidden if any case in it breaks a limit, allowed if it has cases and all of them
// are within the limits, unknown if no case fell in it. The grids must be valid.
OperatingEnvelope operating_envelope(std::span<const LimitRecord> records,
                                     const HeadingGrid& headings, const SpeedGrid& speeds);

// ---- margin envelope -------------------------------------------------------------------------
//
// The same grids (heading and speed, or relative wind direction and speed) holding the worst
// margin of the cases in each cell instead of a verdict: margin = allowable - value, so >= 0 is
// within the limit, exactly where operating_envelope says allowed.

struct MarginRecord {
  double heading_deg = 0.0;
  double speed_kn = 0.0;
  double margin = 0.0;  // NaN (a case without a result) counts as -infinity: never allowed
};

struct MarginEnvelope {
  HeadingGrid headings;
  SpeedGrid speeds;
  int n_headings = 0;
  std::vector<double> worst;  // [heading * speeds.n + speed]; NaN where no case fell
  std::size_t ignored = 0;    // records off the speed grid or with a non-finite heading

  double at(int heading, int speed) const {
    return worst[static_cast<std::size_t>(heading) * static_cast<std::size_t>(speeds.n) +
                 static_cast<std::size_t>(speed)];
  }
};

// The smallest margin per cell (with mirroring, as operating_envelope). The grids must be valid.
MarginEnvelope margin_envelope(std::span<const MarginRecord> records, const HeadingGrid& headings,
                               const SpeedGrid& speeds);

// The verdicts of a margin envelope: allowed where the worst margin is >= 0, forbidden where it
// is below, unknown where no case fell (identical to operating_envelope over limit_record).
OperatingEnvelope verdicts_of(const MarginEnvelope& m);

}  // namespace dicamp::postproc
