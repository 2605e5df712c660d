// A small RAII layer over the HDF5 C API for case results. No HDF5 type or header leaks out of
// this file: handles are opaque 64-bit integers (hid_t is int64_t in HDF5 >= 1.10).
//
// Every failure throws RunError "<file>: <object path>: <what> (HDF5: <innermost message>)";
// a writer builds its file in memory and writes it to disk in close() (or the destructor), so
// disk errors come from close(): "<file>: cannot write HDF5 file: No space left on device".
// HDF5's own automatic printing of its error stack to stderr is switched off (per thread, as
// thread-safe HDF5 keeps one error stack per thread).
//
// Threads: Debian's libhdf5 is built thread-safe with one global lock, so separate
// H5Writer/H5Reader objects may be used from different threads (calls are serialised, not
// parallel). One object must not be used by two threads at once.
//
// Atomic output: write to the AtomicFile's temporary and commit after close():
//   AtomicFile out(path); H5Writer h5(out.temp_path()); ...; h5.close(); out.commit();
//
// Object paths are absolute or relative to the root ("a/b" == "/a/b"); "/" is the root group.
//
// Seal: every file an H5Writer writes starts with a 512-byte HDF5 user block (HDF5, h5py and
// h5dump skip it) holding one line, "dicamp-seal 1 fnv1a64:<16 hex> bytes:<n>\n", the FNV-1a 64
// of the n bytes after the block. A reader that has no other record of a file (a folder
// without its store, a store being rebuilt) opens it with H5Open::sealed: the whole file is
// checked before libhdf5 parses any of it, because libhdf5 1.10 is not safe on damaged input
// (a fuzzed global heap reaches an overlapping memcpy in H5HG_read). The check costs one read
// of the file (FNV-1a runs at ~1 GB/s); the file is then opened from disk, which is safe while
// the campaign folder's lock keeps writers out (folder_lock.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace dicamp::campaign {

struct WriteOptions {
  bool compress = false;  // chunked + deflate (gzip); RunError if the filter is unavailable
  int deflate_level = 4;  // 0..9
  bool shuffle = true;    // byte shuffle before deflate (only with compress)
  // Chunk extent along the first dimension (other dimensions whole). > 0 makes the dataset
  // chunked even without compression; 0 = automatic (~256 KiB chunks) when compressing.
  std::size_t chunk_rows = 0;
};

class H5Writer {
 public:
  explicit H5Writer(const std::string& path);  // creates or truncates the file
  ~H5Writer();  // closes (writes) the file unless close() was called; never throws
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  H5Writer(H5Writer&& other) noexcept;
  H5Writer& operator=(H5Writer&&) = delete;

  const std::string& path() const { return path_; }

  // Creates the group and any missing parents; an existing group is left as is.
  void create_group(const std::string& path);

  // Datasets (missing parent groups are created). `dims` empty means 1-D of data.size();
  // otherwise the product of dims must equal data.size() (row-major, C order).
  void write(const std::string& path, std::span<const double> data,
             std::vector<std::size_t> dims = {}, const WriteOptions& options = {});
  void write(const std::string& path, std::span<const std::int64_t> data,
             std::vector<std::size_t> dims = {}, const WriteOptions& options = {});
  // 1-D dataset of variable-length UTF-8 strings (no embedded NUL bytes).
  void write_strings(const std::string& path, const std::vector<std::string>& values);

  // Scalar attribute on a group or dataset ("/" for the root); replaces an existing one.
  // Strings are variable-length UTF-8.
  void set_attr(const std::string& object_path, const std::string& name, double value);
  void set_attr(const std::string& object_path, const std::string& name, std::int64_t value);
  void set_attr(const std::string& object_path, const std::string& name, std::string_view value);
  void set_attr(const std::string& object_path, const std::string& name, const char* value) {
    set_attr(object_path, name, std::string_view(value));
  }
  // Any other integer type (int, std::size_t, ...) is stored as int64; RunError if it does not
  // fit. bool is deliberately not accepted: store 0/1 explicitly.
  template <class T>
  requires(std::numeric_limits<T>::is_integer && !std::is_same_v<T, bool> &&
           !std::is_same_v<T, std::int64_t>) void set_attr(const std::string& object_path,
                                                           const std::string& name, T value) {
    if constexpr (static_cast<std::uintmax_t>(std::numeric_limits<T>::max()) >
                  static_cast<std::uintmax_t>(std::numeric_limits<std::int64_t>::max())) {
      if (value > static_cast<T>(std::numeric_limits<std::int64_t>::max()))
        throw_attr_out_of_range(object_path, name);
    }
    set_attr(object_path, name, static_cast<std::int64_t>(value));
  }

  // Writes the file to disk and closes it; throws RunError on failure (the file on disk is then
  // incomplete: write to an AtomicFile's temporary). Later calls are no-ops; any other
  // operation after close() throws.
  void close();
  // After close(): file_checksum() of the bytes close() wrote, computed from memory (no read
  // back). "" before.
  const std::string& written_checksum() const { return written_checksum_; }

 private:
  [[noreturn]] void throw_attr_out_of_range(const std::string& object_path,
                                            const std::string& name) const;
  void write_numeric(const std::string& path, const void* data, std::size_t count,
                     std::vector<std::size_t> dims, const WriteOptions& options, bool is_double);
  void check_open() const;

  std::string path_;
  std::int64_t file_ = -1;  // hid_t
  int fd_ = -1;             // the file on disk, written by close()
  std::string written_checksum_;
};

// Why the file at `path` is not an intact sealed file ("" when it is): missing, shorter than
// its seal says, no seal (not written by dicamp's H5Writer, or before seals), or damaged.
// Never parses the file with HDF5.
std::string h5_seal_problem(const std::string& path);

enum class H5Open {
  trusted,  // the caller has verified the file (a store checksum) or it is the user's own input
  sealed,   // check the seal first: RunError "<file>: damaged or unsealed: <why>" before HDF5 reads
            // it
};

class H5Reader {
 public:
  // Read-only; RunError if missing, not HDF5, or (H5Open::sealed) its seal does not hold.
  explicit H5Reader(const std::string& path, H5Open open = H5Open::trusted);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  H5Reader(H5Reader&& other) noexcept;
  H5Reader& operator=(H5Reader&&) = delete;

  const std::string& path() const { return path_; }

  // Numeric datasets, converted to the requested type by HDF5. read_doubles accepts integer
  // and float datasets; read_int64s only integer ones. `dims` (if given) receives the shape
  // (empty for a scalar dataset).
  std::vector<double> read_doubles(const std::string& path,
                                   std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::int64_t> read_int64s(const std::string& path,
                                        std::vector<std::size_t>* dims = nullptr) const;
  // A 1-D numeric dataset in blocks of at most `block` values: `on_block(std::span<const
  // double>)` is called in order, so memory stays at one block whatever the dataset's length
  // (streaming rainflow over stored turning points). Returns the number of values.
  template <class OnBlock>
  std::size_t read_doubles_blocked(const std::string& path, std::size_t block,
                                   OnBlock&& on_block) const {
    std::vector<double> buffer;
    const std::size_t n = dataset_size(path);
    for (std::size_t offset = 0; offset < n; offset += block) {
      read_doubles_slice(path, offset, std::min(block, n - offset), buffer);
      on_block(std::span<const double>(buffer));
    }
    return n;
  }
  // Number of elements of a dataset; values [offset, offset + count) of a 1-D dataset.
  std::size_t dataset_size(const std::string& path) const;
  void read_doubles_slice(const std::string& path, std::size_t offset, std::size_t count,
                          std::vector<double>& out) const;
  // Variable- or fixed-length string dataset (any rank, flattened).
  std::vector<std::string> read_strings(const std::string& path) const;

  double attr_double(const std::string& object_path, const std::string& name) const;
  std::int64_t attr_int(const std::string& object_path, const std::string& name) const;
  std::string attr_string(const std::string& object_path, const std::string& name) const;
  bool has_attr(const std::string& object_path, const std::string& name) const;

  // True if a group or dataset exists at `path` (false for missing parents).
  bool exists(const std::string& path) const;
  // Names (not paths) of the members of a group, sorted by name.
  std::vector<std::string> list(const std::string& group_path) const;

 private:
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
};

}  // namespace dicamp::campaign
