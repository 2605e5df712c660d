// WAMIT `.4` motion RAO files (rao_formats.hpp: read_wamit_rao4).
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "campaign/config/rao_convention.hpp"
#include "campaign/config/rao_formats.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/types.hpp"

namespace dicamp::campaign {
namespace {

using namespace rao_detail;

constexpr std::array<const char*, 7> kWamitFields = {"PER", "BETA", "I", "Mod", "Pha", "Re", "Im"};

struct WamitRecord {
  int line = 0;
  double period = 0.0, beta = 0.0;
  int mode = 0;
  core::Complex value;  // Re + i Im as written (non-dimensional, WAMIT axes)
};

[[noreturn]] void fail_line(const std::string& path, int line, const std::string& what) {
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> split_blanks(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

double parse_field(const std::string& path, int line, int index, std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v, std::chars_format::general);
  if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    fail_line(path, line,
              std::string("field ") + std::to_string(index + 1) + " (" + kWamitFields[index] +
                  ") = '" + std::string(s) + "': not a finite number");
  return v;
}

int parse_mode(const std::string& path, int line, std::string_view s) {
  int mode = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), mode);
  if (ec != std::errc() || ptr != s.data() + s.size())
    fail_line(path, line, "field 3 (I) = '" + std::string(s) + "': not an integer mode number");
  if (mode < 1 || mode > 6)
    fail_line(path, line,
              "field 3 (I) = " + std::to_string(mode) +
                  ": mode must be 1..6 (one rigid body; generalised modes and multi-body files "
                  "are not supported)");
  return mode;
}

// Mod/Pha and Re/Im say the same thing twice; when they disagree the columns are not what the
// .4 layout says (a .3 force file, a shifted column, a hand edit), so stop rather than guess.
// 1% tolerates the 4-6 significant digits WAMIT prints.
void check_polar_matches(const std::string& path, int line, double mod, double pha_deg,
                         core::Complex value) {
  const core::Complex polar = std::polar(mod, core::deg2rad(pha_deg));
  if (std::abs(polar - value) <= 1e-2 * std::max(mod, std::abs(value)) + 1e-12) return;
  fail_line(path, line,
            "Mod = " + core::number_text(mod) + ", Pha = " + core::number_text(pha_deg) +
                " deg disagree with Re = " + core::number_text(value.real()) +
                ", Im = " + core::number_text(value.imag()) +
                ": not a WAMIT .4 line (PER BETA I Mod Pha Re Im)");
}

std::optional<WamitRecord> parse_wamit_line(const std::string& path, int line,
                                            std::string_view text) {
  const auto f = split_blanks(text);
  if (f.empty()) return std::nullopt;
  if (f.size() != kWamitFields.size())
    fail_line(path, line,
              std::to_string(f.size()) +
                  " fields, expected 7 (PER BETA I Mod Pha Re Im; truncated line?)");
  WamitRecord r;
  r.line = line;
  r.period = parse_field(path, line, 0, f[0]);
  r.beta = parse_field(path, line, 1, f[1]);
  r.mode = parse_mode(path, line, f[2]);
  const double mod = parse_field(path, line, 3, f[3]);
  const double pha = parse_field(path, line, 4, f[4]);
  r.value = {parse_field(path, line, 5, f[5]), parse_field(path, line, 6, f[6])};
  if (mod < 0) fail_line(path, line, "field 4 (Mod) = " + std::string(f[3]) + ": must be >= 0");
  check_polar_matches(path, line, mod, pha, r.value);
  return r;
}

std::vector<WamitRecord> read_wamit_records(const std::string& path) {
  const std::string text = read_input_file(path);
  std::vector<WamitRecord> records;
  std::string_view rest = text;
  int line = 0;
  while (!rest.empty()) {
    ++line;
    const auto nl = rest.find('\n');
    std::string_view l = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    auto r = parse_wamit_line(path, line, l);
    // PER = 0 (omega = 0) and PER < 0 (omega = infinity) are WAMIT's limit cases, not waves: a
    // motion RAO there is a static offset or zero, and the table holds its end values anyway.
    if (r && r->period > 0) records.push_back(*r);
  }
  if (records.empty()) throw InputError(path + ": no RAO lines with a period > 0");
  return records;
}

// The six modes of one (period, beta), and the line that first named it.
struct WamitGroup {
  int first_line = 0;
  std::array<std::optional<core::Complex>, 6> modes;
};
using WamitKey = std::pair<double, double>;  // period, beta

std::map<WamitKey, WamitGroup> group_wamit(const std::string& path,
                                           const std::vector<WamitRecord>& records) {
  std::map<WamitKey, WamitGroup> groups;
  for (const auto& r : records) {
    auto& g = groups[{r.period, r.beta}];
    if (g.first_line == 0) g.first_line = r.line;
    auto& slot = g.modes[r.mode - 1];
    if (slot) {
      fail_line(path, r.line,
                "mode " + std::to_string(r.mode) +
                    " appears twice for PER = " + core::number_text(r.period) +
                    " s, BETA = " + core::number_text(r.beta) + " deg");
    }
    slot = r.value;
  }
  return groups;
}

void check_wamit_grid(const std::string& path, const std::map<WamitKey, WamitGroup>& groups,
                      const std::set<double>& periods, const std::set<double>& betas) {
  std::map<double, int> period_line;  // first line of each period, to point at the gap
  for (const auto& [key, g] : groups)
    if (!period_line.count(key.first) || g.first_line < period_line[key.first])
      period_line[key.first] = g.first_line;
  for (double per : periods) {
    for (double beta : betas) {
      const std::string at =
          "PER = " + core::number_text(per) + " s, BETA = " + core::number_text(beta) + " deg";
      const auto it = groups.find({per, beta});
      if (it == groups.end())
        fail_line(path, period_line[per],
                  "no lines for " + at + ": the file must be a full grid of periods x headings");
      std::string missing;
      for (int d = 0; d < 6; ++d)
        if (!it->second.modes[d]) missing += (missing.empty() ? "" : ", ") + std::to_string(d + 1);
      if (missing.empty()) continue;
      fail_line(path, it->second.first_line,
                at + " has no line for mode(s) " + missing +
                    ": all six rigid-body modes are needed (fixed modes or a truncated file?)");
    }
  }
}

}  // namespace

core::RaoTable read_wamit_rao4(const std::string& path, const WamitOptions& opt) {
  if (!(opt.ulen_m > 0.0) || !std::isfinite(opt.ulen_m)) {
    throw InputError(
        path + ": ULEN = " + core::number_text(opt.ulen_m) +
        " m: give WAMIT's length scale (> 0) used for the run; rotations are stored per A/ULEN");
  }
  check_speed(opt.speed_kn, path);
  const auto records = read_wamit_records(path);
  const auto groups = group_wamit(path, records);
  std::set<double> period_set, beta_set;
  for (const auto& [key, g] : groups) {
    period_set.insert(key.first);
    beta_set.insert(key.second);
  }
  check_wamit_grid(path, groups, period_set, beta_set);

  const std::vector<double> periods(period_set.begin(), period_set.end());
  const std::vector<double> betas(beta_set.begin(), beta_set.end());
  std::vector<double> omegas, headings;
  for (double per : periods) omegas.push_back(core::kTwoPi / per);
  for (double beta : betas) headings.push_back(core::deg2rad(dicamp_heading_deg(beta)));
  const Axis w = sorted_axis(omegas), h = sorted_axis(headings);
  if (const auto dup = first_duplicate(h)) {
    fail_line(path, groups.at({periods.front(), betas[dup->second]}).first_line,
              "BETA = " + core::number_text(betas[dup->first]) + " and " +
                  core::number_text(betas[dup->second]) + " deg are the same wave heading");
  }

  core::RaoTable t = empty_table(w, h, opt.speed_kn);
  for (std::size_t ih = 0; ih < h.values.size(); ++ih) {
    for (std::size_t iw = 0; iw < w.values.size(); ++iw) {
      const auto& g = groups.at({periods[w.source[iw]], betas[h.source[ih]]});
      for (int d = 0; d < 6; ++d) {
        const double scale = d < 3 ? 1.0 : 1.0 / opt.ulen_m;  // per A/ULEN -> rad per m
        t.at(0, ih, iw, d) = to_dicamp(scale * *g.modes[d], d);
      }
    }
  }
  check_valid(t, path);
  return t;
}

}  // namespace dicamp::campaign
