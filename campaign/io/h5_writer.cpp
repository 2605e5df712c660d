// H5Writer (h5_io.hpp): a case result file built in memory and written, sealed, in one go.
#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <utility>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/h5_support.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

static_assert(std::is_same_v<hid_t, std::int64_t>,
              "opaque handles in h5_io.hpp assume int64 hid_t");

using namespace h5_detail;

// The file is built in memory by HDF5's core driver (no backing store) and written to disk by
// close() in one write() loop. Disk errors (ENOSPC, EFBIG, EIO) thus come back as one errno,
// reported as "<file>: cannot write HDF5 file: No space left on device", and HDF5 never holds
// a file whose close failed half-way (HDF5 1.10 then crashes in its atexit clean-up).
H5Writer::H5Writer(const std::string& path) : path_(path) {
  silence_hdf5();
  do {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0)
    fail(path_, "", std::string("cannot create HDF5 file: ") + std::strerror(errno), false);
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  constexpr std::size_t kIncrement = 256 * 1024;  // memory grows in these steps
  if (!fapl.ok() || H5Pset_fapl_core(fapl.get(), kIncrement, false) < 0) {
    ::close(std::exchange(fd_, -1));
    fail(path_, "", "cannot create file access property list");
  }
  Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!fcpl.ok() || H5Pset_userblock(fcpl.get(), kSealBytes) < 0) {
    ::close(std::exchange(fd_, -1));
    fail(path_, "", "cannot create file creation property list");
  }
  file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (file_ < 0) {
    ::close(std::exchange(fd_, -1));
    fail(path_, "", "cannot create HDF5 file");
  }
}

H5Writer::H5Writer(H5Writer&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, -1)),
      fd_(std::exchange(other.fd_, -1)),
      written_checksum_(std::move(other.written_checksum_)) {}

H5Writer::~H5Writer() {
  try {
    close();
  } catch (const std::exception&) {
    // Never throws: a writer destroyed unclosed (an exception on the way) keeps what it can.
  }
}

void H5Writer::check_open() const {
  if (file_ < 0) throw RunError(path_ + ": HDF5 file already closed");
  silence_hdf5();
}

void H5Writer::close() {
  if (file_ < 0) return;
  silence_hdf5();
  const hid_t f = std::exchange(file_, -1);
  std::vector<char> image;
  const bool flushed = H5Fflush(f, H5F_SCOPE_LOCAL) >= 0;
  const ssize_t size = flushed ? H5Fget_file_image(f, nullptr, 0) : -1;
  if (size > 0) {
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(f, image.data(), image.size()) != size) image.clear();
  }
  if (image.empty()) {
    const std::string msg = take_hdf5_message();
    H5Fclose(f);
    ::close(std::exchange(fd_, -1));
    throw RunError(path_ + ": cannot close HDF5 file" +
                   (msg.empty() ? "" : " (HDF5: " + msg + ")"));
  }
  if (H5Fclose(f) < 0) {  // in memory: nothing left to flush, but report what HDF5 says
    ::close(std::exchange(fd_, -1));
    fail(path_, "", "cannot close HDF5 file");
  }
  const int fd = std::exchange(fd_, -1);
  const std::vector<char> seal = seal_of(image);
  const std::vector<char>* const parts[] = {&seal, &image};
  for (const std::vector<char>* part : parts) {
    const char* p = part->data();
    std::size_t left = part->size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int err = errno;
        ::close(fd);
        throw RunError(path_ + ": cannot write HDF5 file: " + std::strerror(err));
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  if (::close(fd) != 0 && errno != EINTR)
    throw RunError(path_ + ": cannot write HDF5 file: " + std::strerror(errno));
  written_checksum_ = format_checksum(fnv1a64(std::string_view(image.data(), image.size()),
                                              fnv1a64(std::string_view(seal.data(), seal.size()))));
}

void H5Writer::create_group(const std::string& path) {
  check_open();
  const std::string p = normalize(path);
  if (p == "/") return;
  if (object_exists(file_, p)) {
    Id obj(H5Oopen(file_, p.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.ok()) fail(path_, p, "cannot open object");
    if (H5Iget_type(obj.get()) != H5I_GROUP) fail(path_, p, "exists and is not a group", false);
    return;
  }
  const Id lcpl = intermediate_groups_lcpl(path_, p);
  Id group(H5Gcreate2(file_, p.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) fail(path_, p, "cannot create group");
}

void H5Writer::write(const std::string& path, std::span<const double> data,
                     std::vector<std::size_t> dims, const WriteOptions& options) {
  write_numeric(path, data.data(), data.size(), std::move(dims), options, true);
}

void H5Writer::write(const std::string& path, std::span<const std::int64_t> data,
                     std::vector<std::size_t> dims, const WriteOptions& options) {
  write_numeric(path, data.data(), data.size(), std::move(dims), options, false);
}

void H5Writer::write_numeric(const std::string& path, const void* data, std::size_t count,
                             std::vector<std::size_t> dims, const WriteOptions& options,
                             bool is_double) {
  check_open();
  const std::string p = normalize(path);
  if (p == "/") fail(path_, p, "the root group cannot be a dataset", false);
  if (dims.empty()) dims = {count};
  if (dims.size() > H5S_MAX_RANK) fail(path_, p, "too many dimensions", false);
  std::size_t product = 1;
  std::string shape;
  for (const std::size_t d : dims) {
    product *= d;
    if (!shape.empty()) shape += 'x';
    shape += std::to_string(d);
  }
  if (product != count)
    fail(path_, p, "dims " + shape + " do not match " + std::to_string(count) + " values", false);

  const std::vector<hsize_t> hdims(dims.begin(), dims.end());
  Id space(H5Screate_simple(static_cast<int>(hdims.size()), hdims.data(), nullptr), H5Sclose);
  if (!space.ok()) fail(path_, p, "cannot create dataspace");
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.ok()) fail(path_, p, "cannot create dataset property list");

  const bool chunked = (options.compress || options.chunk_rows > 0) && count > 0;
  if (chunked) {
    constexpr std::size_t kElement = 8;  // both double and int64
    constexpr std::size_t kAutoChunkBytes = 256 * 1024;
    constexpr std::size_t kMaxChunkBytes = 0xFFFFFFFFu;  // HDF5's 4 GiB chunk limit
    const std::size_t row_bytes = kElement * (count / dims[0]);
    std::size_t rows = options.chunk_rows > 0
                           ? options.chunk_rows
                           : std::max<std::size_t>(1, kAutoChunkBytes / row_bytes);
    rows = std::min(rows, dims[0]);
    if (row_bytes > kMaxChunkBytes / rows)
      fail(path_, p, "chunk of " + std::to_string(rows) + " rows exceeds HDF5's 4 GiB limit",
           false);
    std::vector<hsize_t> chunk = hdims;
    chunk[0] = rows;
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0)
      fail(path_, p, "cannot set chunking");
  }
  if (options.compress && count > 0) {
    if (options.deflate_level < 0 || options.deflate_level > 9)
      fail(path_, p, "deflate level " + std::to_string(options.deflate_level) + " not in [0, 9]",
           false);
    unsigned config = 0;
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0 ||
        H5Zget_filter_info(H5Z_FILTER_DEFLATE, &config) < 0 ||
        (config & H5Z_FILTER_CONFIG_ENCODE_ENABLED) == 0)
      fail(path_, p, "deflate compression is not available in this HDF5 library");
    if (options.shuffle && H5Pset_shuffle(dcpl.get()) < 0) fail(path_, p, "cannot set shuffle");
    if (H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.deflate_level)) < 0)
      fail(path_, p, "cannot set deflate");
  }

  const Id lcpl = intermediate_groups_lcpl(path_, p);
  const hid_t file_type = is_double ? H5T_IEEE_F64LE : H5T_STD_I64LE;
  const hid_t mem_type = is_double ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  Id ds(H5Dcreate2(file_, p.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
        H5Dclose);
  if (!ds.ok()) fail(path_, p, "cannot create dataset");
  if (count > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(path_, p, "cannot write dataset");
}

void H5Writer::write_strings(const std::string& path, const std::vector<std::string>& values) {
  check_open();
  const std::string p = normalize(path);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].find('\0') != std::string::npos)
      fail(path_, p, "string " + std::to_string(i) + " contains a NUL byte", false);
    ptrs.push_back(values[i].c_str());
  }
  Id type(vlen_utf8_string_type(), H5Tclose);
  if (!type.ok()) fail(path_, p, "cannot create string type");
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!space.ok()) fail(path_, p, "cannot create dataspace");
  const Id lcpl = intermediate_groups_lcpl(path_, p);
  Id ds(H5Dcreate2(file_, p.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
  if (!ds.ok()) fail(path_, p, "cannot create dataset");
  // The variable-length conversion runs through a type-conversion buffer that HDF5 callocs at
  // its default size (1 MiB) on every write unless told otherwise: ~1 ms of memset per string
  // dataset. Size it to the data instead.
  Id dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (!dxpl.ok() ||
      H5Pset_buffer(dxpl.get(), std::max<std::size_t>(4096, 32 * n), nullptr, nullptr) < 0)
    fail(path_, p, "cannot create transfer property list");
  if (n > 0 && H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, dxpl.get(), ptrs.data()) < 0)
    fail(path_, p, "cannot write dataset");
}

namespace {

void put_scalar_attr(const std::string& file_path, hid_t file, const std::string& object,
                     const std::string& name, hid_t file_type, hid_t mem_type, const void* buf) {
  const std::string p = normalize(object);
  const std::string label = attr_label(p, name);
  if (!object_exists(file, p)) fail(file_path, p, "no such group or dataset", false);
  Id obj(H5Oopen(file, p.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) fail(file_path, p, "cannot open object");
  const htri_t exists = H5Aexists(obj.get(), name.c_str());
  if (exists < 0) fail(file_path, label, "cannot check attribute");
  if (exists > 0 && H5Adelete(obj.get(), name.c_str()) < 0)
    fail(file_path, label, "cannot replace attribute");
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok()) fail(file_path, label, "cannot create dataspace");
  Id attr(H5Acreate2(obj.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose);
  if (!attr.ok()) fail(file_path, label, "cannot create attribute");
  if (H5Awrite(attr.get(), mem_type, buf) < 0) fail(file_path, label, "cannot write attribute");
}

}  // namespace

void H5Writer::set_attr(const std::string& object_path, const std::string& name, double value) {
  check_open();
  put_scalar_attr(path_, file_, object_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5Writer::set_attr(const std::string& object_path, const std::string& name,
                        std::int64_t value) {
  check_open();
  put_scalar_attr(path_, file_, object_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void H5Writer::set_attr(const std::string& object_path, const std::string& name,
                        std::string_view value) {
  check_open();
  const std::string label = attr_label(normalize(object_path), name);
  if (value.find('\0') != std::string_view::npos)
    fail(path_, label, "string contains a NUL byte", false);
  Id type(vlen_utf8_string_type(), H5Tclose);
  if (!type.ok()) fail(path_, label, "cannot create string type");
  const std::string copy(value);
  const char* ptr = copy.c_str();
  put_scalar_attr(path_, file_, object_path, name, type.get(), type.get(), &ptr);
}

void H5Writer::throw_attr_out_of_range(const std::string& object_path,
                                       const std::string& name) const {
  fail(path_, attr_label(normalize(object_path), name), "integer value does not fit in int64",
       false);
}

}  // namespace dicamp::campaign
