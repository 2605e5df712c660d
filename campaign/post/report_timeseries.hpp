// The stored time series of a case around a peak, for the report's worst cases: read from the
// case file's /timeseries (README "HDF5 layout") through H5Reader, never a failure of the
// report (a file without time series, or one that cannot be read or whose seal does not hold,
// gives a note instead).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dicamp::campaign {

struct PeakWindow {
  std::string note;  // why there is no plot ("" when there is one)
  // The channel whose peak centres the window: the hotspot's own where it is stored as a time
  // series; else (hotspot_stored false) the first stored term of the hotspot's derived channel,
  // the first stored channel of its unit, or the first stored series.
  std::string centre;
  bool hotspot_stored = false;
  double t_peak = 0.0, value_peak = 0.0, t_from = 0.0, t_to = 0.0;
  struct Channel {
    std::string name, unit;
    std::vector<double> t, v;  // at most max_points samples (min/max per bucket beyond)
  };
  std::vector<Channel> channels;  // the centre first, then the others in stored order
  std::size_t not_shown = 0;      // stored channels beyond max_channels
};

// The samples within half the window of the largest |value| of the centre channel after the
// ramp-in (/turning_points from_t_s), within the same stored window when the case keeps only
// the windows around its peaks. The window is the file's peak_window_s, else default_window_s.
PeakWindow read_peak_window(const std::string& file, const std::string& hotspot_channel,
                            double default_window_s, std::size_t max_channels = 4,
                            std::size_t max_points = 1200);

}  // namespace dicamp::campaign
