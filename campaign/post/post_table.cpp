#include "campaign/post/post_table.hpp"

#include <charconv>

namespace dicamp::campaign::post_detail {
namespace {

bool table_numeric_cell(const std::string& s) {
  if (s == "inf" || s == "-inf" || s == "nan") return true;
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return !s.empty() && ec == std::errc() && p == end;
}

// Numbers ("n") and short single words such as case ids ("k", at most 16 characters: a case id)
// stay on one line; longer text wraps, preferably after '_', ',' and '/'.
const char* table_cell_class(const std::string& s) {
  if (table_numeric_cell(s)) return " class=\"n\"";
  if (s.size() <= 16 && s.find_first_of(" ,") == std::string::npos) return " class=\"k\"";
  return "";
}

std::string table_breakable(const std::string& text) {
  std::string o;
  for (char c : svg::escape(text))
    o += (c == '_' || c == ',' || c == '/') ? c + std::string("<wbr>") : std::string(1, c);
  return o;
}

}  // namespace

std::string Table::html(std::size_t max_rows) const {
  std::string s = "<table><tr>";
  for (const auto& h : header) s += "<th>" + table_breakable(h) + "</th>";
  s += "</tr>\n";
  for (std::size_t k = 0; k < rows.size() && k < max_rows; ++k) {
    s += "<tr>";
    for (const auto& c : rows[k]) {
      const char* cls = table_cell_class(c);
      s += std::string("<td") + cls + ">" + (*cls ? svg::escape(c) : table_breakable(c)) + "</td>";
    }
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

}  // namespace dicamp::campaign::post_detail
