// Writes a table of named columns (one time series per column, unit in the name) to CSV or
// HDF5, chosen by the output file's extension, atomically (nothing appears until complete).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dicamp::campaign {

struct Record {
  std::vector<std::string> names;  // "time_s", "heave_m", ...
  std::vector<std::string> units;  // "s", "m", ...
  std::vector<std::vector<double>> columns;
  std::vector<std::pair<std::string, std::string>> attributes;  // written as HDF5 root attrs /
                                                                // CSV comment lines
  void add(std::string name, std::string unit) {
    names.push_back(std::move(name));
    units.push_back(std::move(unit));
    columns.emplace_back();
  }
};

enum class RecordFormat { csv, hdf5 };
// InputError naming the option when the extension is neither .csv nor .h5/.hdf5.
RecordFormat record_format_for(const std::string& path, const std::string& option_name);

// HDF5 layout: one 1-D float64 dataset per column under `group`, each with attribute "unit";
// the record attributes on the root group.
void write_record(const std::string& path, const Record& r, const std::string& group = "/record");

}  // namespace dicamp::campaign
