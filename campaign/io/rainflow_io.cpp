#include "campaign/io/rainflow_io.hpp"

#include <charconv>
#include <filesystem>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& h : names) list += (list.empty() ? "" : ", ") + h;
  return list;
}

std::size_t read_h5_blocked(const std::string& file, const std::string& column, std::size_t block,
                            const std::function<void(std::span<const double>)>& on_block) {
  H5Reader r(file);
  for (const std::string g : {"/record/", "/timeseries/"})
    if (r.exists(g + column)) return r.read_doubles_blocked(g + column, block, on_block);
  std::vector<std::string> have;
  for (const std::string g : {"/record", "/timeseries"})
    if (r.exists(g))
      for (const auto& n : r.list(g)) have.push_back(n);
  throw InputError("--column " + column + ": no such record in " + file +
                   " (it has: " + joined(have) + ")");
}

}  // namespace

std::size_t read_signal_blocked(const std::string& file, const std::string& column,
                                std::size_t block,
                                const std::function<void(std::span<const double>)>& on_block) {
  if (std::filesystem::path(file).extension() == ".h5")
    return read_h5_blocked(file, column, block, on_block);
  const auto pick = [&](const std::vector<std::string>& header) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return static_cast<int>(i);
    throw InputError("--column " + column + ": no such column in " + file +
                     " (columns: " + joined(header) + ")");
  };
  return read_csv_column_blocked(file, pick, block, on_block);
}

CycleTableWriter::CycleTableWriter(const std::string& path, bool with_index)
    : file_(path), buffer_(std::size_t{1} << 20, '\0') {
  pos_ = buffer_.data();
  end_ = pos_ + buffer_.size();
  const std::string header =
      with_index ? "range,mean,count,from,to,from_index,to_index\n" : "range,mean,count,from,to\n";
  pos_ = std::copy(header.begin(), header.end(), pos_);
}

void CycleTableWriter::put(double v, char end) {
  pos_ = std::to_chars(pos_, end_, v).ptr;
  *pos_++ = end;
}

void CycleTableWriter::add(const postproc::Cycle& c, std::size_t from_index, std::size_t to_index) {
  add(c);
  pos_[-1] = ',';  // the row goes on
  pos_ = std::to_chars(pos_, end_, from_index).ptr;
  *pos_++ = ',';
  pos_ = std::to_chars(pos_, end_, to_index).ptr;
  *pos_++ = '\n';
}

void CycleTableWriter::flush() {
  file_.write(std::string_view(buffer_.data(), static_cast<std::size_t>(pos_ - buffer_.data())));
  pos_ = buffer_.data();
}

void CycleTableWriter::commit() {
  flush();
  file_.commit();
}

}  // namespace dicamp::campaign
