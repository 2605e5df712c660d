// `dicamp rainflow`'s streaming parts: the signal read in blocks (HDF5 dataset or CSV column,
// memory independent of the record length) and the per-cycle table written with a buffered
// formatter (core::significant9_pair, two values at a time, into one 1 MiB buffer, without
// CsvWriter's per-row checks: 9 significant digits, not the shortest round-trip text, see README
// "dicamp rainflow").
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>

#include "campaign/io/atomic_file.hpp"
#include "core/number_text.hpp"
#include "postproc/rainflow.hpp"

namespace dicamp::campaign {

// Samples of `column` (a /record or /timeseries dataset of an .h5 file, or a CSV column) in
// blocks of at most `block`; returns the number of samples. InputError naming what the file has
// when the column is missing.
std::size_t read_signal_blocked(const std::string& file, const std::string& column,
                                std::size_t block,
                                const std::function<void(std::span<const double>)>& on_block);

// read_signal_blocked on a reader thread, `depth` blocks ahead of the caller's on_block (run on
// the calling thread): reading (HDF5, CSV parsing) overlaps the counting. Memory: depth + 1
// blocks. The reader's exceptions are rethrown here.
std::size_t read_signal_prefetched(const std::string& file, const std::string& column,
                                   std::size_t block,
                                   const std::function<void(std::span<const double>)>& on_block,
                                   std::size_t depth = 2);

// range, mean, count, from, to[, from_index, to_index] per cycle, committed atomically.
class CycleTableWriter {
 public:
  CycleTableWriter(const std::string& path, bool with_index);
  void add(const postproc::Cycle& c) {
    if (end_ - pos_ < kRowMax) flush();
    pos_ = core::significant9_pair(pos_, c.range, c.mean, ',', ',');
    // Counts are 1 or 0.5 (their text, without the call).
    if (c.count == 1.0) {
      *pos_++ = '1', *pos_++ = ',';
    } else if (c.count == 0.5) {
      *pos_++ = '0', *pos_++ = '.', *pos_++ = '5', *pos_++ = ',';
    } else {
      put(c.count);
    }
    pos_ = core::significant9_pair(pos_, c.from, c.to, ',', '\n');
    ++rows_;
  }
  void add(const postproc::Cycle& c, std::size_t from_index, std::size_t to_index);
  void commit();
  std::size_t rows() const { return rows_; }

 private:
  static constexpr std::ptrdiff_t kRowMax = 7 * 32;
  void put(double v, char end = ',');
  void flush();

  AtomicFile file_;
  std::string buffer_;
  char *pos_, *end_;
  std::size_t rows_ = 0;
};

}  // namespace dicamp::campaign
