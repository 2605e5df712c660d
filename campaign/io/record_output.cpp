#include "campaign/io/record_output.hpp"

#include <span>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

RecordFormat record_format_for(const std::string& path, const std::string& option_name) {
  if (ends_with(path, ".csv")) return RecordFormat::csv;
  if (ends_with(path, ".h5") || ends_with(path, ".hdf5")) return RecordFormat::hdf5;
  throw InputError(option_name + " " + path + ": unknown output format (use .csv or .h5)");
}

void write_record(const std::string& path, const Record& r, const std::string& group) {
  const std::size_t rows = r.columns.empty() ? 0 : r.columns.front().size();
  if (record_format_for(path, "output") == RecordFormat::csv) {
    std::vector<std::string> comments;
    for (const auto& [k, v] : r.attributes) comments.push_back(k + ": " + v);
    CsvWriter w(path, r.names, r.units, comments);
    std::vector<double> row(r.columns.size());
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t c = 0; c < r.columns.size(); ++c) row[c] = r.columns[c][i];
      w.row(row);
    }
    w.commit();
    return;
  }
  AtomicFile out(path);
  {
    H5Writer h5(out.temp_path());
    for (const auto& [k, v] : r.attributes) h5.set_attr("/", k, std::string_view(v));
    h5.create_group(group);
    for (std::size_t c = 0; c < r.columns.size(); ++c) {
      const std::string ds = group + "/" + r.names[c];
      WriteOptions opt;
      opt.compress = rows > 4096;
      h5.write(ds, std::span<const double>(r.columns[c]), {}, opt);
      h5.set_attr(ds, "unit", std::string_view(r.units[c]));
    }
    h5.close();
  }
  out.commit();
}

}  // namespace dicamp::campaign
