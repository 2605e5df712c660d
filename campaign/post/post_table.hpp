// The CSV/HTML table and the figure of a post output set, shared by the files that write them
// (post_output.cpp, post_envelope_output.cpp).
#pragma once

#include <string>
#include <vector>

#include "campaign/post/svg_plot.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::post_detail {

// Ten significant digits: the post tables are read by people and spreadsheets, not read back.
inline std::string num(double v) { return core::significant_text(v, 10); }

inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// A CSV table of text and numbers (RFC 4180 quoting), written atomically; its HTML in
// post_table.cpp.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string csv() const {
    std::string s;
    for (std::size_t i = 0; i < header.size(); ++i)
      s.append(i ? "," : "").append(csv_field(header[i]));
    s += "\n";
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) s.append(i ? "," : "").append(csv_field(r[i]));
      s += "\n";
    }
    return s;
  }
  // The table as every HTML page shows it (the report, compare.html, the envelope pages):
  // numbers (class "n") and short single words (class "k", a case id) kept on one line, other
  // text cells and headers wrapping (preferably after '_', ',' and '/') so that it fits the page.
  std::string html(std::size_t max_rows = 1000) const;
};

struct Figure {
  std::string file, caption, svg;
};

// A name as part of a file name: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string safe(const std::string& name);

}  // namespace dicamp::campaign::post_detail
