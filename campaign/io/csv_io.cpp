#include "campaign/io/csv_io.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>
#include <unordered_set>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };

NumberStatus parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '+' || s.front() == '-') return NumberStatus::not_a_number;
  }
  if (s.empty()) return NumberStatus::not_a_number;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != end) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

std::string shown(std::string_view field) {
  constexpr std::size_t kMax = 40;
  if (field.size() <= kMax) return std::string(field);
  return std::string(field.substr(0, kMax)) + "...";
}

std::string where(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

// The header's rules: named, unique columns, not all numbers.
std::vector<std::string> parse_header(const std::vector<std::string_view>& fields,
                                      const std::string& path, int line_no) {
  std::unordered_set<std::string_view> seen;
  bool all_numeric = true;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].empty())
      throw InputError(where(path, line_no) + "header column " + std::to_string(i + 1) +
                       " has no name");
    if (!seen.insert(fields[i]).second)
      throw InputError(where(path, line_no) + "duplicate column '" + std::string(fields[i]) + "'");
    double ignored;
    if (parse_double(fields[i], ignored) != NumberStatus::ok) all_numeric = false;
  }
  if (all_numeric)
    throw InputError(where(path, line_no) + "expected a header naming the columns, found numbers");
  return {fields.begin(), fields.end()};
}

// A row's rules: as many fields as the header, each a finite number.
void parse_row(const std::vector<std::string_view>& fields, const std::vector<std::string>& header,
               const std::string& path, int line_no, std::vector<double>& values) {
  if (fields.size() != header.size())
    throw InputError(where(path, line_no) + std::to_string(fields.size()) +
                     (fields.size() == 1 ? " field" : " fields") + ", header has " +
                     std::to_string(header.size()));
  values.resize(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const NumberStatus status = parse_double(fields[i], values[i]);
    if (status == NumberStatus::ok) continue;
    const char* rule = status == NumberStatus::not_finite     ? "not a finite number"
                       : status == NumberStatus::out_of_range ? "out of range for a double"
                                                              : "not a number";
    throw InputError(where(path, line_no) + "column '" + header[i] + "' = '" + shown(fields[i]) +
                     "': " + rule);
  }
}

void append_double(std::string& out, double v) { out += core::number_text(v); }

void check_csv_text(const std::string& path, std::string_view what, std::string_view text,
                    bool allow_comma) {
  if ((!allow_comma && text.find(',') != std::string_view::npos) ||
      text.find_first_of("\r\n") != std::string_view::npos)
    throw RunError(path + ": CSV " + std::string(what) + " '" + std::string(text) +
                   "' contains a comma or line break");
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable read_numeric_csv(const std::string& path) {
  const std::string text = read_input_file(path);
  CsvTable table;
  table.path = path;

  std::string_view rest = text;
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark
  int line_no = 0;
  bool have_header = false;
  std::vector<double> values;
  while (!rest.empty()) {
    ++line_no;
    const auto nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view body = trim(line);
    if (body.empty() || body.front() == '#') continue;

    const auto fields = split_commas(body);
    if (!have_header) {
      table.header = parse_header(fields, path, line_no);
      table.header_line = line_no;
      have_header = true;
      continue;
    }
    parse_row(fields, table.header, path, line_no, values);
    table.rows.push_back(values);
    table.row_line.push_back(line_no);
  }
  // Every error names a line: the first of an empty file, else the last one read.
  if (!have_header)
    throw InputError(
        where(path, std::max(line_no, 1)) +
        (line_no == 0 ? "empty file (no header)" : "no header (only comments and blank lines)"));
  return table;
}

std::size_t read_csv_column_blocked(const std::string& path,
                                    const std::function<int(const std::vector<std::string>&)>& pick,
                                    std::size_t block,
                                    const std::function<void(std::span<const double>)>& on_block) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(path + ": cannot open: " + std::strerror(errno));
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);
  std::vector<char> chunk(std::size_t{1} << 20);
  std::string carry;  // a line cut by the chunk boundary
  std::vector<std::string> header;
  std::vector<double> values, out;
  int line_no = 0, column = -1;
  std::size_t rows = 0;
  bool first = true;
  auto line = [&](std::string_view l) {
    ++line_no;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    const std::string_view body = trim(l);
    if (body.empty() || body.front() == '#') return;
    const auto fields = split_commas(body);
    if (header.empty()) {
      header = parse_header(fields, path, line_no);
      column = pick(header);
      return;
    }
    parse_row(fields, header, path, line_no, values);
    out.push_back(values[static_cast<std::size_t>(column)]);
    ++rows;
    if (out.size() == block) on_block(out), out.clear();
  };
  for (std::size_t n; (n = std::fread(chunk.data(), 1, chunk.size(), f)) > 0;) {
    std::string_view rest(chunk.data(), n);
    if (first && rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);
    first = false;
    for (std::size_t nl; (nl = rest.find('\n')) != std::string_view::npos;) {
      if (carry.empty()) {
        line(rest.substr(0, nl));
      } else {
        carry.append(rest.substr(0, nl));
        line(carry);
        carry.clear();
      }
      rest.remove_prefix(nl + 1);
    }
    carry.append(rest);
  }
  if (std::ferror(f)) throw InputError(path + ": read error");
  if (!carry.empty()) line(carry);
  if (header.empty())
    throw InputError(where(path, std::max(line_no, 1)) + (line_no == 0 ? "empty file (no header)"
                                                                       : "no header (only comments "
                                                                         "and blank lines)"));
  if (!out.empty()) on_block(out);
  return rows;
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns,
                     std::vector<std::string> units, const std::vector<std::string>& comments)
    : file_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw RunError(path + ": CSV needs at least one column");
  if (!units.empty() && units.size() != columns_.size())
    throw RunError(path + ": " + std::to_string(units.size()) + " units for " +
                   std::to_string(columns_.size()) + " CSV columns");
  std::unordered_set<std::string_view> seen;
  for (const auto& c : columns_) {
    check_csv_text(path, "column name", c, false);
    if (trim(c).empty() || trim(c) != c || c.front() == '#')
      throw RunError(path + ": invalid CSV column name '" + c + "'");
    if (!seen.insert(c).second) throw RunError(path + ": duplicate CSV column '" + c + "'");
  }
  for (const auto& comment : comments) {
    std::string_view rest = comment;
    for (;;) {
      const auto nl = rest.find('\n');
      std::string_view line = rest.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      buffer_ += line.empty() ? "#" : "# ";
      buffer_ += line;
      buffer_ += '\n';
      if (nl == std::string_view::npos) break;
      rest.remove_prefix(nl + 1);
    }
  }
  if (!units.empty()) {
    buffer_ += "# units: ";
    for (std::size_t i = 0; i < units.size(); ++i) {
      check_csv_text(path, "unit", units[i], false);
      if (i) buffer_ += ", ";
      buffer_ += units[i].empty() ? "-" : units[i];
    }
    buffer_ += '\n';
  }
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) buffer_ += ',';
    buffer_ += columns_[i];
  }
  buffer_ += '\n';
}

void CsvWriter::row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw RunError(path() + ": CSV row with " + std::to_string(values.size()) + " values for " +
                   std::to_string(columns_.size()) + " columns");
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw RunError(path() + ": row " + std::to_string(rows_ + 1) + " column '" + columns_[i] +
                     "' is not finite (" + core::number_text(values[i]) + ")");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) buffer_ += ',';
    append_double(buffer_, values[i]);
  }
  buffer_ += '\n';
  ++rows_;
  flush_if_large();
}

void CsvWriter::flush_if_large() {
  if (buffer_.size() >= (1u << 20)) {
    file_.write(buffer_);
    buffer_.clear();
  }
}

void CsvWriter::commit() {
  file_.write(buffer_);
  buffer_.clear();
  file_.commit();
}

}  // namespace dicamp::campaign
