// Numeric CSV tables (motion records, RAO tables, results) with file:line error messages.
//
// Format read: UTF-8 text, LF or CRLF line ends. A line whose first non-blank character is '#'
// is a comment; blank lines are skipped. The first other line is the header: comma-separated
// column names, trimmed of spaces/tabs, non-empty and unique. Every further line is a row of
// exactly header.size() comma-separated finite numbers (decimal or exponent notation, optional
// leading '+'; no NaN, inf, hex floats, thousands separators or trailing text). No quoting.
#pragma once

#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/io/atomic_file.hpp"

namespace dicamp::campaign {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_line;  // 1-based file line of each row, for callers' own messages
  int header_line = 0;        // 1-based file line of the header

  int column(std::string_view name) const;  // index in header, -1 if absent
};

// Throws InputError: "no such file: p", "p:1: empty file (no header)", "p:4: no header (only
// comments and blank lines)",
// "p:9: 5 fields, header has 14", "p:17: column 'heave_m' = 'abc': not a number",
// "p:17: column 'heave_m' = 'nan': not a finite number", "p:3: duplicate column 'x'", ...
CsvTable read_numeric_csv(const std::string& path);

// One column of a numeric CSV, streamed in blocks of at most `block` values (memory: one block
// and one line, whatever the file's length), with read_numeric_csv's rules and messages for
// every line. `pick` gets the header and returns the column's index (or throws).
// Returns the number of rows.
std::size_t read_csv_column_blocked(const std::string& path,
                                    const std::function<int(const std::vector<std::string>&)>& pick,
                                    std::size_t block,
                                    const std::function<void(std::span<const double>)>& on_block);

// Writes a numeric CSV through an AtomicFile: nothing appears at `path` until commit().
// Values are written in the shortest form that reads back to the identical double
// (std::to_chars), so read_numeric_csv(write(x)) == x bit for bit.
class CsvWriter {
 public:
  // `columns`: header names; dicamp puts the unit in the name ("time_s", "heave_m").
  // `units`: empty, or one unit per column, written as the comment line "# units: s, m, rad"
  // just above the header. `comments`: lines written first, each prefixed with "# ".
  // Names must be non-empty and free of ',', '#' at the start, CR and LF (RunError otherwise).
  CsvWriter(const std::string& path, std::vector<std::string> columns,
            std::vector<std::string> units = {}, const std::vector<std::string>& comments = {});

  // One row of exactly columns().size() finite values (RunError otherwise: the reader would
  // reject NaN/inf, so they are refused here rather than producing an unreadable file).
  void row(std::span<const double> values);
  void row(std::initializer_list<double> values) { row(std::span(values.begin(), values.size())); }

  // Flushes, fsyncs and renames onto the final path. Without it the file never appears.
  void commit();

  const std::string& path() const { return file_.final_path(); }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows_written() const { return rows_; }

 private:
  void flush_if_large();

  AtomicFile file_;
  std::vector<std::string> columns_;
  std::string buffer_;
  std::size_t rows_ = 0;
};

}  // namespace dicamp::campaign
