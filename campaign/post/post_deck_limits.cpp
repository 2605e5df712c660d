// The deck-motion limits an envelope states in the report: a `dicamp quasistatic --limits`
// deck_limits.csv (campaign/cli/cli_deck_limits.cpp) read back and summarised per wind speed.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "campaign/io/atomic_file.hpp"
#include "campaign/post/post.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

constexpr const char* kRays[4] = {"roll_stbd", "roll_port", "pitch_up", "pitch_down"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// A limit cell: a number, or empty where no mode reaches zero below 90 deg.
double limit_value(const std::string& text, const std::string& where) {
  if (text.empty()) return 90.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !(v >= 0.0 && v <= 90.0))
    throw InputError(where + ": '" + text + "' is not a limit in [0, 90] deg");
  return v;
}

// A CSV file of `dicamp quasistatic --limits` as text: its header and its non-empty rows with
// their line numbers, every row as wide as the header.
struct TextCsv {
  std::string file, what;  // what: "deck_limits.csv" for messages
  std::vector<std::string> header;
  std::vector<std::pair<int, std::vector<std::string>>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw InputError(file + ":1: no column " + name + " (not a " + what +
                       " of `dicamp quasistatic --limits`)");
    return static_cast<std::size_t>(it - header.begin());
  }
};

TextCsv read_text_csv(const std::string& file, const char* what) {
  TextCsv t{file, what, {}, {}};
  std::stringstream in(read_input_file(file));
  std::string line;
  if (!std::getline(in, line)) throw InputError(file + ":1: empty file");
  t.header = split(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f = split(line);
    if (f.size() != t.header.size())
      throw InputError(file + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                       " fields, the header has " + std::to_string(t.header.size()));
    t.rows.emplace_back(n, std::move(f));
  }
  return t;
}

}  // namespace

std::vector<DeckLimitRow> read_deck_limits(const std::string& file) {
  const TextCsv csv = read_text_csv(file, "deck_limits.csv");
  const std::size_t speed = csv.column("wind_speed_kn");
  std::size_t limit[4], mode[4];
  for (int r = 0; r < 4; ++r) {
    limit[r] = csv.column(std::string(kRays[r]) + "_deg");
    mode[r] = csv.column(std::string(kRays[r]) + "_mode");
  }
  std::map<double, DeckLimitRow> rows;
  for (const auto& [n, f] : csv.rows) {
    const std::string where = file + ":" + std::to_string(n);
    char* end = nullptr;
    const double kn = std::strtod(f[speed].c_str(), &end);
    if (f[speed].empty() || *end != '\0' || !(kn >= 0.0 && kn <= 1000.0))
      throw InputError(where + ": wind_speed_kn '" + f[speed] + "' is not a wind speed");
    auto [it, fresh] = rows.try_emplace(kn);
    DeckLimitRow& row = it->second;
    for (int r = 0; r < 4; ++r) {
      const double v = limit_value(f[limit[r]], where);
      if (fresh || v < row.limit_deg[r]) {
        row.limit_deg[r] = v;
        row.mode[r] = f[mode[r]];
      }
    }
    row.wind_kn = kn;
  }
  if (rows.empty()) throw InputError(file + ":2: no rows");
  std::vector<DeckLimitRow> out;
  for (auto& [kn, row] : rows) out.push_back(std::move(row));
  return out;
}

std::vector<DeckBoundaryPoint> read_calm_deck_boundary(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return {};
  const TextCsv csv = read_text_csv(file, "deck_boundary.csv");
  const std::size_t speed = csv.column("wind_speed_kn"), roll = csv.column("roll_deg"),
                    pitch = csv.column("pitch_deg");
  std::vector<DeckBoundaryPoint> out;
  double calm = 0.0;
  for (const auto& [n, f] : csv.rows) {
    const std::string where = file + ":" + std::to_string(n);
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const std::string& text = f[k == 0 ? speed : k == 1 ? roll : pitch];
      char* end = nullptr;
      v[k] = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !(std::abs(v[k]) <= 1000.0))
        throw InputError(where + ": '" + text + "' is not a number of the boundary");
    }
    if (out.empty() || v[0] < calm) out.clear(), calm = v[0];
    if (v[0] == calm) out.push_back({v[1], v[2]});
  }
  if (!out.empty()) out.push_back(out.front());  // closed
  return out;
}

}  // namespace dicamp::campaign
