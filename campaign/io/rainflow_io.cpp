#include "campaign/io/rainflow_io.hpp"

#include <charconv>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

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

namespace {

// Blocks handed from the reader thread to the consumer through a bounded set of buffers.
class BlockQueue {
 public:
  explicit BlockQueue(std::size_t depth) : free_(depth + 1) {}
  // Reader side: a free buffer to fill (false: the consumer stopped), then publish it.
  bool acquire(std::vector<double>& buffer) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return stop_ || !free_.empty(); });
    if (stop_) return false;
    buffer = std::move(free_.back());
    free_.pop_back();
    return true;
  }
  void publish(std::vector<double>&& buffer) {
    const std::lock_guard lock(mutex_);
    full_.push_back(std::move(buffer));
    changed_.notify_all();
  }
  void close(std::exception_ptr error) {
    const std::lock_guard lock(mutex_);
    done_ = true;
    error_ = error;
    changed_.notify_all();
  }
  // Consumer side: the next block in `out` (its previous one goes back), false at the end.
  bool take(std::vector<double>& out) {
    std::unique_lock lock(mutex_);
    if (out.capacity() > 0) free_.push_back(std::move(out));
    changed_.notify_all();
    changed_.wait(lock, [&] { return done_ || !full_.empty(); });
    if (full_.empty()) return false;
    out = std::move(full_.front());
    full_.pop_front();
    return true;
  }
  void stop() {
    const std::lock_guard lock(mutex_);
    stop_ = true;
    changed_.notify_all();
  }
  std::exception_ptr error() {
    const std::lock_guard lock(mutex_);
    return error_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::vector<double>> free_;
  std::deque<std::vector<double>> full_;
  bool done_ = false, stop_ = false;
  std::exception_ptr error_;
};

struct Stopped {};  // the consumer gave up: the reader unwinds quietly

// The reader thread's work: HDF5 slices straight into the queue's buffers, CSV blocks copied.
std::size_t produce(const std::string& file, const std::string& column, std::size_t block,
                    BlockQueue& queue) {
  std::vector<double> buffer;
  if (std::filesystem::path(file).extension() == ".h5") {
    H5Reader r(file);
    std::string path;
    for (const std::string g : {"/record/", "/timeseries/"})
      if (path.empty() && r.exists(g + column)) path = g + column;
    if (path.empty()) return read_h5_blocked(file, column, block, {});  // throws the message
    const std::size_t n = r.dataset_size(path);
    for (std::size_t offset = 0; offset < n; offset += block) {
      if (!queue.acquire(buffer)) throw Stopped{};
      r.read_doubles_slice(path, offset, std::min(block, n - offset), buffer);
      queue.publish(std::move(buffer));
    }
    return n;
  }
  return read_signal_blocked(file, column, block, [&](std::span<const double> b) {
    if (!queue.acquire(buffer)) throw Stopped{};
    buffer.assign(b.begin(), b.end());
    queue.publish(std::move(buffer));
  });
}

}  // namespace

std::size_t read_signal_prefetched(const std::string& file, const std::string& column,
                                   std::size_t block,
                                   const std::function<void(std::span<const double>)>& on_block,
                                   std::size_t depth) {
  BlockQueue queue(depth);
  std::size_t samples = 0;
  std::thread reader([&] {
    std::exception_ptr error;
    try {
      samples = produce(file, column, block, queue);
    } catch (const Stopped&) {
    } catch (...) {
      error = std::current_exception();
    }
    queue.close(error);
  });
  std::vector<double> current;
  try {
    while (queue.take(current)) on_block(current);
  } catch (...) {
    queue.stop();
    reader.join();
    throw;
  }
  reader.join();
  if (const auto error = queue.error()) std::rethrow_exception(error);
  return samples;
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
  pos_ = core::significant9_chars(pos_, v);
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
