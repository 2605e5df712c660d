#include "campaign/post/report_timeseries.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <span>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"

namespace dicamp::campaign {
namespace {

using namespace result_schema;

// The stored channels: /timeseries' datasets but the time and window index.
std::vector<std::string> stored_channels(const H5Reader& r, std::size_t samples) {
  std::vector<std::string> out;
  for (const std::string& n : r.list(kTimeseries.path)) {
    const std::string p = timeseries(n);
    if (p == kTimeseriesTime.path || p == kTimeseriesWindow.path) continue;
    if (r.dataset_size(p) == samples) out.push_back(n);
  }
  return out;
}

// The stored series that stands for the hotspot's channel: the channel itself; else the first
// stored term of its formula (a derived channel's `derived` attribute names its channels); else
// the first stored channel of its unit; else the first stored.
std::string centre_channel(const H5Reader& r, const std::string& hotspot_channel,
                           const std::vector<std::string>& names) {
  if (std::find(names.begin(), names.end(), hotspot_channel) != names.end()) return hotspot_channel;
  const std::string tp = turning_points(hotspot_channel);
  if (r.exists(tp) && r.has_attr(tp, kDerivedAttr)) {
    // append: GCC 12 reports a false -Wrestrict for a literal + std::string.
    const std::string formula = std::string(" ").append(r.attr_string(tp, kDerivedAttr)) + " ";
    for (const std::string& n : names)
      if (formula.find(std::string(" ").append(n) + " ") != std::string::npos) return n;
  }
  if (r.exists(tp) && r.has_attr(tp, kUnitAttr)) {
    const std::string unit = r.attr_string(tp, kUnitAttr);
    for (const std::string& n : names)
      if (r.has_attr(timeseries(n), kUnitAttr) && r.attr_string(timeseries(n), kUnitAttr) == unit)
        return n;
  }
  return names.front();
}

// Index of the largest |value| at or after from_t (the ramp-in excluded, as the peak
// statistics exclude it); npos when no sample qualifies.
std::size_t peak_index(const H5Reader& r, const std::string& path, const std::vector<double>& t,
                       double from_t) {
  std::size_t best = std::string::npos, i = 0;
  double top = -1.0;
  r.read_doubles_blocked(path, 65536, [&](std::span<const double> block) {
    for (double v : block) {
      if (t[i] >= from_t - 1e-12 && std::isfinite(v) && std::abs(v) > top)
        top = std::abs(v), best = i;
      ++i;
    }
  });
  return best;
}

// Min and max per bucket, in time order: the peaks survive the thinning.
void thin(std::vector<double>& t, std::vector<double>& v, std::size_t max_points) {
  if (v.size() <= max_points || max_points < 4) return;
  const std::size_t buckets = max_points / 2, n = v.size();
  std::vector<double> tt, vv;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    if (lo >= hi) continue;
    const auto [mn, mx] = std::minmax_element(v.begin() + static_cast<std::ptrdiff_t>(lo),
                                              v.begin() + static_cast<std::ptrdiff_t>(hi));
    for (auto it : mn < mx ? std::array{mn, mx} : std::array{mx, mn}) {
      tt.push_back(t[static_cast<std::size_t>(it - v.begin())]);
      vv.push_back(*it);
    }
  }
  t = std::move(tt);
  v = std::move(vv);
}

void read_window(const H5Reader& r, const std::string& hotspot_channel, double default_window_s,
                 std::size_t max_channels, std::size_t max_points, PeakWindow& w) {
  if (!r.exists(kTimeseriesTime.path)) {
    w.note = "no time series stored (the campaign's timeseries_channels is empty)";
    return;
  }
  const std::vector<double> t = r.read_doubles(kTimeseriesTime.path);
  std::vector<std::string> names = stored_channels(r, t.size());
  if (names.empty() || t.empty()) {
    w.note = "no time series stored (the campaign's timeseries_channels is empty)";
    return;
  }
  const auto centre =
      std::find(names.begin(), names.end(), centre_channel(r, hotspot_channel, names));
  w.hotspot_stored = *centre == hotspot_channel;
  std::rotate(names.begin(), centre, centre + 1);
  w.centre = names.front();
  const double from_t = r.has_attr(kTpFromT.object, kTpFromT.name)
                            ? r.attr_double(kTpFromT.object, kTpFromT.name)
                            : 0.0;
  const std::size_t peak = peak_index(r, timeseries(w.centre), t, from_t);
  if (peak == std::string::npos) {
    w.note = "no stored sample of " + w.centre + " after the ramp-in";
    return;
  }
  const double win = r.has_attr(kPeakWindow.object, kPeakWindow.name)
                         ? r.attr_double(kPeakWindow.object, kPeakWindow.name)
                         : default_window_s;
  const std::vector<std::int64_t> window_of = r.exists(kTimeseriesWindow.path)
                                                  ? r.read_int64s(kTimeseriesWindow.path)
                                                  : std::vector<std::int64_t>(t.size(), 0);
  auto inside = [&](std::size_t i) {
    return window_of.at(i) == window_of.at(peak) && std::abs(t[i] - t[peak]) <= 0.5 * win;
  };
  std::size_t lo = peak, hi = peak + 1;
  while (lo > 0 && inside(lo - 1)) --lo;
  while (hi < t.size() && inside(hi)) ++hi;
  w.t_peak = t[peak];
  w.t_from = t[lo];
  w.t_to = t[hi - 1];
  w.not_shown = names.size() > max_channels ? names.size() - max_channels : 0;
  names.resize(std::min(names.size(), max_channels));
  for (const std::string& n : names) {
    PeakWindow::Channel c{n,
                          "",
                          std::vector<double>(t.begin() + static_cast<std::ptrdiff_t>(lo),
                                              t.begin() + static_cast<std::ptrdiff_t>(hi)),
                          {}};
    const std::string p = timeseries(n);
    if (r.has_attr(p, kUnitAttr)) c.unit = r.attr_string(p, kUnitAttr);
    r.read_doubles_slice(p, lo, hi - lo, c.v);
    if (n == w.centre) w.value_peak = c.v.at(peak - lo);
    thin(c.t, c.v, max_points);
    w.channels.push_back(std::move(c));
  }
}

}  // namespace

PeakWindow read_peak_window(const std::string& file, const std::string& hotspot_channel,
                            double default_window_s, std::size_t max_channels,
                            std::size_t max_points) {
  PeakWindow w;
  try {
    // Checked again here, not only by post: the report reads the files after post's check
    // (another step, maybe another day), and a plot of damaged samples would look like data.
    const H5Reader r(file, H5Open::sealed);
    read_window(r, hotspot_channel, default_window_s, max_channels, max_points, w);
  } catch (const std::exception& e) {
    w = PeakWindow{};
    w.note = std::string("time series not readable: ") + e.what();
  }
  return w;
}

}  // namespace dicamp::campaign
