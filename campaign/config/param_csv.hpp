// Reads described number lists (core/param.hpp, v.number_list) from the columns of a numeric CSV
// table (campaign/io/csv_io.hpp) that their keys name, each value under its description's rule:
// the visitor that makes a description a CSV file's columns. Errors are KeyErrors at the row's
// line: "curve.csv:5: stress_pa = -1: must be > 0", "curve.csv:1: cycles: missing column".
// Other kinds of parameter are not columns: they are left to the file that names the table.
//
//   SnTablePoints pts;
//   CsvColumns in(read_numeric_csv(path));
//   describe(in, pts);   // pts.stress_pa, pts.cycles from the columns stress_pa and cycles
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "campaign/config/key_error.hpp"
#include "campaign/io/csv_io.hpp"
#include "core/param.hpp"
#include "core/validation.hpp"

namespace dicamp::campaign {

class CsvColumns {
 public:
  explicit CsvColumns(CsvTable table) : csv_(std::move(table)) {}

  void number_list(const core::Param& p, std::vector<double>& x) const {
    const std::string key(p.key);
    const int c = csv_.column(key);
    if (c < 0) throw KeyError(csv_.path, csv_.header_line, key, -1, ": missing column");
    x.clear();
    x.reserve(csv_.rows.size());
    for (std::size_t i = 0; i < csv_.rows.size(); ++i) {
      const double v = csv_.rows[i][static_cast<std::size_t>(c)];
      if (const auto e = core::rule_problem(p.rule, v))
        throw KeyError(csv_.path, csv_.row_line[i], key, -1, core::field_message("", v, *e));
      x.push_back(core::to_si(p.unit, v));
    }
  }
  template <class T>
  void file(const core::Param&, T&) const {}

 private:
  CsvTable csv_;
};

}  // namespace dicamp::campaign
