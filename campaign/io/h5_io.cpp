#include "campaign/io/h5_io.hpp"

#include <hdf5.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <utility>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_id.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

static_assert(std::is_same_v<hid_t, std::int64_t>,
              "opaque handles in h5_io.hpp assume int64 hid_t");

namespace {

// Thread-safe HDF5 keeps the automatic error printer per thread: switch it off in each thread.
void silence_hdf5() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

// The innermost message of this thread's HDF5 error stack (then cleared), or "".
std::string take_hdf5_message() {
  std::string msg;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
        if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
        return 0;
      },
      &msg);
  H5Eclear2(H5E_DEFAULT);
  return msg;
}

// "<file>: <object>: <what> (HDF5: <message>)"; object may be empty for file-level errors.
[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what,
                       bool with_hdf5_message = true) {
  std::string msg = file + ": ";
  if (!object.empty()) msg += object + ": ";
  msg += what;
  const std::string detail = with_hdf5_message ? take_hdf5_message() : std::string();
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  throw RunError(msg);
}

using Id = H5Id;

std::string normalize(const std::string& path) {
  std::string p = path.empty() || path.front() != '/' ? "/" + path : path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

std::string attr_label(const std::string& object, const std::string& name) {
  return object + " attribute '" + name + "'";
}

// True if every link along `p` exists and the final one resolves to an object.
bool object_exists(hid_t file, const std::string& p) {
  if (p == "/") return true;
  std::size_t pos = 1;
  for (;;) {
    const auto slash = p.find('/', pos);
    const std::string prefix = p.substr(0, slash);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  const htri_t ok = H5Oexists_by_name(file, p.c_str(), H5P_DEFAULT);
  if (ok < 0) H5Eclear2(H5E_DEFAULT);
  return ok > 0;
}

hid_t file_access_plist() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
#if H5_VERSION_GE(1, 10, 7)
  // Do not fail on file systems without lock support (NFS, Lustre); still lock where possible.
  if (fapl >= 0) H5Pset_file_locking(fapl, true, true);
#endif
  return fapl;
}

// Link-creation property list that creates missing parent groups.
Id intermediate_groups_lcpl(const std::string& file, const std::string& p) {
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if (!lcpl.ok() || H5Pset_create_intermediate_group(lcpl.get(), 1) < 0)
    fail(file, p, "cannot create link property list");
  return lcpl;
}

hid_t vlen_utf8_string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return t;
  if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    H5Tclose(t);
    return -1;
  }
  return t;
}

herr_t reclaim_vlen(hid_t type, hid_t space, void* buf) {
#if H5_VERSION_GE(1, 12, 0)
  return H5Treclaim(type, space, H5P_DEFAULT, buf);
#else
  return H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf);
#endif
}

std::vector<std::size_t> extent(const std::string& file, const std::string& p, hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(file, p, "cannot read dataspace");
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space, d.data(), nullptr) < 0)
    fail(file, p, "cannot read dataspace");
  return {d.begin(), d.end()};
}

std::size_t element_count(const std::string& file, const std::string& p, hid_t space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) fail(file, p, "cannot read dataspace");
  return static_cast<std::size_t>(n);
}

// Reads a string-typed dataset or attribute whose type is `type` and space `space`.
// `read(mem_type, buffer)` performs H5Dread or H5Aread.
template <class ReadFn>
std::vector<std::string> read_string_values(const std::string& file, const std::string& label,
                                            hid_t type, hid_t space, ReadFn read) {
  const std::size_t n = element_count(file, label, space);
  std::vector<std::string> out;
  out.reserve(n);
  if (n == 0) return out;
  const htri_t variable = H5Tis_variable_str(type);
  if (variable < 0) fail(file, label, "cannot inspect string type");
  if (variable > 0) {
    Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!mem.ok() || H5Tset_size(mem.get(), H5T_VARIABLE) < 0 ||
        H5Tset_cset(mem.get(), H5Tget_cset(type)) < 0)
      fail(file, label, "cannot build string memory type");
    std::vector<char*> ptrs(n, nullptr);
    if (read(mem.get(), ptrs.data()) < 0) fail(file, label, "cannot read strings");
    struct Reclaim {
      hid_t mem, space;
      std::vector<char*>& ptrs;
      ~Reclaim() { reclaim_vlen(mem, space, ptrs.data()); }
    } reclaim{mem.get(), space, ptrs};
    for (char* s : ptrs) out.emplace_back(s != nullptr ? s : "");
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  if (size == 0) fail(file, label, "cannot inspect string type");
  Id mem(H5Tcopy(type), H5Tclose);
  if (!mem.ok()) fail(file, label, "cannot build string memory type");
  const bool space_padded = H5Tget_strpad(type) == H5T_STR_SPACEPAD;
  std::vector<char> buf(n * size, '\0');
  if (read(mem.get(), buf.data()) < 0) fail(file, label, "cannot read strings");
  for (std::size_t i = 0; i < n; ++i) {
    std::string_view s(buf.data() + i * size, size);
    s = s.substr(0, s.find('\0'));
    if (space_padded) s = s.substr(0, s.find_last_not_of(' ') + 1);
    out.emplace_back(s);
  }
  return out;
}

constexpr std::size_t kSealBytes = 512;  // the smallest user block HDF5 allows
constexpr const char* kSealFormat = "dicamp-seal 1 fnv1a64:%016llx bytes:%llu\n";

// The user block that seals `image`. HDF5 reserves the block (H5Pset_userblock) but leaves it
// out of the file image it returns, so the block is written before the image.
std::vector<char> seal_of(const std::vector<char>& image) {
  std::vector<char> block(kSealBytes, '\0');
  const std::uint64_t h = fnv1a64(std::string_view(image.data(), image.size()));
  std::snprintf(block.data(), kSealBytes, kSealFormat, static_cast<unsigned long long>(h),
                static_cast<unsigned long long>(image.size()));
  return block;
}

}  // namespace

std::string h5_seal_problem(const std::string& path) {
  // One read of the file in blocks: the user block kept, the rest only hashed.
  std::string block;
  std::uint64_t body = 0, hash = fnv1a64({});
  try {
    read_file_blocks(path, "for its seal", [&](std::string_view b) {
      if (block.size() < kSealBytes) {
        const std::size_t take = std::min(b.size(), kSealBytes - block.size());
        block.append(b.substr(0, take));
        b.remove_prefix(take);
      }
      hash = fnv1a64(b, hash);
      body += b.size();
    });
  } catch (const std::exception& e) {
    return e.what();
  }
  if (block.size() < kSealBytes) return std::to_string(block.size()) + " bytes, shorter than its seal";
  unsigned long long h = 0, n = 0;
  const std::string head(block.data(), ::strnlen(block.data(), kSealBytes));
  char again[kSealBytes] = {};
  // Parsed, then printed again and compared: scanf alone accepts other whitespace and signs.
  if (std::sscanf(head.c_str(), "dicamp-seal 1 fnv1a64:%16llx bytes:%llu", &h, &n) != 2 ||
      std::snprintf(again, sizeof again, kSealFormat, h, n) <= 0 || head != again)
    return "no dicamp seal in its first 512 bytes (not written by dicamp, written before seals, or damaged there)";
  if (n != body)
    return std::to_string(body) + " bytes after the seal, which records " + std::to_string(n) + " (truncated or extended)";
  if (hash != h) return "its bytes fail the seal's checksum (damaged)";
  for (std::size_t i = head.size(); i < kSealBytes; ++i)
    if (block[i] != '\0') return "bytes after the seal line in its user block (damaged)";
  return {};
}

// ---- H5Writer --------------------------------------------------------------------------------

// The file is built in memory by HDF5's core driver (no backing store) and written to disk by
// close() in one write() loop. Disk errors (ENOSPC, EFBIG, EIO) thus come back as one errno,
// reported as "<file>: cannot write HDF5 file: No space left on device", and HDF5 never holds
// a file whose close failed half-way (HDF5 1.10 then crashes in its atexit clean-up).
H5Writer::H5Writer(const std::string& path) : path_(path) {
  silence_hdf5();
  do {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) fail(path_, "", std::string("cannot create HDF5 file: ") + std::strerror(errno), false);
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
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, -1)),
      fd_(std::exchange(other.fd_, -1)), written_checksum_(std::move(other.written_checksum_)) {}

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
    throw RunError(path_ + ": cannot close HDF5 file" + (msg.empty() ? "" : " (HDF5: " + msg + ")"));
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
  if (!dxpl.ok() || H5Pset_buffer(dxpl.get(), std::max<std::size_t>(4096, 32 * n), nullptr, nullptr) < 0)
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

// ---- H5Reader --------------------------------------------------------------------------------

H5Reader::H5Reader(const std::string& path, H5Open open) : path_(path) {
  silence_hdf5();
  if (open == H5Open::sealed)
    if (const std::string why = h5_seal_problem(path_); !why.empty())
      throw RunError(path_ + ": damaged or unsealed: " + why);
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0)
    fail(path_, "", std::string("cannot open HDF5 file: ") + std::strerror(errno), false);
  const htri_t is_hdf5 = H5Fis_hdf5(path_.c_str());
  if (is_hdf5 == 0) fail(path_, "", "not an HDF5 file", false);
  if (is_hdf5 < 0) fail(path_, "", "cannot open HDF5 file");
  Id fapl(file_access_plist(), H5Pclose);
  if (!fapl.ok()) fail(path_, "", "cannot create file access property list");
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (file_ < 0) fail(path_, "", "cannot open HDF5 file");
}

H5Reader::H5Reader(H5Reader&& other) noexcept
    : path_(std::move(other.path_)), file_(std::exchange(other.file_, -1)) {}

H5Reader::~H5Reader() {
  if (file_ >= 0) {
    silence_hdf5();
    H5Fclose(file_);
    H5Eclear2(H5E_DEFAULT);
  }
}

namespace {

// Opens dataset `p` (normalised), or fails naming the file and dataset.
Id open_dataset(const std::string& file_path, hid_t file, const std::string& p) {
  if (!object_exists(file, p)) fail(file_path, p, "no such dataset", false);
  Id ds(H5Dopen2(file, p.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) fail(file_path, p, "cannot open dataset");
  return ds;
}

template <class T>
std::vector<T> read_numeric(const std::string& file_path, hid_t file, const std::string& path,
                            std::vector<std::size_t>* dims) {
  silence_hdf5();
  constexpr bool kWantDouble = std::is_same_v<T, double>;
  const std::string p = normalize(path);
  Id ds = open_dataset(file_path, file, p);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  if (!type.ok()) fail(file_path, p, "cannot read datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (kWantDouble && cls != H5T_FLOAT && cls != H5T_INTEGER)
    fail(file_path, p, "is not a numeric dataset", false);
  if (!kWantDouble && cls != H5T_INTEGER) fail(file_path, p, "is not an integer dataset", false);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.ok()) fail(file_path, p, "cannot read dataspace");
  std::vector<T> out(element_count(file_path, p, space.get()));
  if (dims != nullptr) *dims = extent(file_path, p, space.get());
  const hid_t mem_type = kWantDouble ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  if (!out.empty() && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(file_path, p, "cannot read dataset");
  return out;
}

// Opens a scalar (single-element) attribute; checks object and attribute existence first.
hid_t open_scalar_attr(const std::string& file_path, hid_t file, const std::string& p,
                       const std::string& name) {
  silence_hdf5();
  if (!object_exists(file, p)) fail(file_path, p, "no such group or dataset", false);
  const std::string label = attr_label(p, name);
  const htri_t exists = H5Aexists_by_name(file, p.c_str(), name.c_str(), H5P_DEFAULT);
  if (exists < 0) fail(file_path, label, "cannot check attribute");
  if (exists == 0) fail(file_path, label, "no such attribute", false);
  const hid_t attr = H5Aopen_by_name(file, p.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) fail(file_path, label, "cannot open attribute");
  return attr;
}

template <class T>
T read_numeric_attr(const std::string& file_path, hid_t file, const std::string& object,
                    const std::string& name) {
  constexpr bool kWantDouble = std::is_same_v<T, double>;
  const std::string p = normalize(object);
  const std::string label = attr_label(p, name);
  Id attr(open_scalar_attr(file_path, file, p, name), H5Aclose);
  Id type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.ok()) fail(file_path, label, "cannot read datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (kWantDouble && cls != H5T_FLOAT && cls != H5T_INTEGER)
    fail(file_path, label, "is not numeric", false);
  if (!kWantDouble && cls != H5T_INTEGER) fail(file_path, label, "is not an integer", false);
  Id space(H5Aget_space(attr.get()), H5Sclose);
  if (!space.ok() || element_count(file_path, label, space.get()) != 1)
    fail(file_path, label, "is not a single value", false);
  T value{};
  if (H5Aread(attr.get(), kWantDouble ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, &value) < 0)
    fail(file_path, label, "cannot read attribute");
  return value;
}

}  // namespace

std::vector<double> H5Reader::read_doubles(const std::string& path,
                                           std::vector<std::size_t>* dims) const {
  return read_numeric<double>(path_, file_, path, dims);
}

std::size_t H5Reader::dataset_size(const std::string& path) const {
  silence_hdf5();
  const std::string p = normalize(path);
  Id ds = open_dataset(path_, file_, p);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.ok()) fail(path_, p, "cannot read dataspace");
  return element_count(path_, p, space.get());
}

void H5Reader::read_doubles_slice(const std::string& path, std::size_t offset, std::size_t count,
                                  std::vector<double>& out) const {
  silence_hdf5();
  const std::string p = normalize(path);
  Id ds = open_dataset(path_, file_, p);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.ok()) fail(path_, p, "cannot read dataspace");
  if (H5Sget_simple_extent_ndims(space.get()) != 1) fail(path_, p, "is not a 1-D dataset", false);
  const std::size_t n = element_count(path_, p, space.get());
  if (offset > n || count > n - offset) fail(path_, p, "slice beyond the end of the dataset", false);
  out.resize(count);
  if (count == 0) return;
  const hsize_t start = offset, len = count;
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &len, nullptr) < 0)
    fail(path_, p, "cannot select slice");
  Id mem(H5Screate_simple(1, &len, nullptr), H5Sclose);
  if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, out.data()) < 0)
    fail(path_, p, "cannot read dataset");
}

std::vector<std::int64_t> H5Reader::read_int64s(const std::string& path,
                                                std::vector<std::size_t>* dims) const {
  return read_numeric<std::int64_t>(path_, file_, path, dims);
}

std::vector<std::string> H5Reader::read_strings(const std::string& path) const {
  silence_hdf5();
  const std::string p = normalize(path);
  Id ds = open_dataset(path_, file_, p);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  if (!type.ok()) fail(path_, p, "cannot read datatype");
  if (H5Tget_class(type.get()) != H5T_STRING) fail(path_, p, "is not a string dataset", false);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.ok()) fail(path_, p, "cannot read dataspace");
  return read_string_values(path_, p, type.get(), space.get(), [&](hid_t mem, void* buf) {
    return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  });
}

double H5Reader::attr_double(const std::string& object_path, const std::string& name) const {
  return read_numeric_attr<double>(path_, file_, object_path, name);
}

std::int64_t H5Reader::attr_int(const std::string& object_path, const std::string& name) const {
  return read_numeric_attr<std::int64_t>(path_, file_, object_path, name);
}

std::string H5Reader::attr_string(const std::string& object_path, const std::string& name) const {
  const std::string p = normalize(object_path);
  const std::string label = attr_label(p, name);
  Id attr(open_scalar_attr(path_, file_, p, name), H5Aclose);
  Id type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.ok()) fail(path_, label, "cannot read datatype");
  if (H5Tget_class(type.get()) != H5T_STRING) fail(path_, label, "is not a string", false);
  Id space(H5Aget_space(attr.get()), H5Sclose);
  if (!space.ok()) fail(path_, label, "cannot read dataspace");
  auto values =
      read_string_values(path_, label, type.get(), space.get(),
                         [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); });
  if (values.size() != 1) fail(path_, label, "is not a single value", false);
  return std::move(values.front());
}

bool H5Reader::has_attr(const std::string& object_path, const std::string& name) const {
  silence_hdf5();
  const std::string p = normalize(object_path);
  if (!object_exists(file_, p)) return false;
  const htri_t exists = H5Aexists_by_name(file_, p.c_str(), name.c_str(), H5P_DEFAULT);
  if (exists < 0) fail(path_, attr_label(p, name), "cannot check attribute");
  return exists > 0;
}

bool H5Reader::exists(const std::string& path) const {
  silence_hdf5();
  return object_exists(file_, normalize(path));
}

std::vector<std::string> H5Reader::list(const std::string& group_path) const {
  silence_hdf5();
  const std::string p = normalize(group_path);
  if (!object_exists(file_, p)) fail(path_, p, "no such group", false);
  Id obj(H5Oopen(file_, p.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) fail(path_, p, "cannot open object");
  if (H5Iget_type(obj.get()) != H5I_GROUP) fail(path_, p, "is not a group", false);
  H5G_info_t info;
  if (H5Gget_info(obj.get(), &info) < 0) fail(path_, p, "cannot read group");
  std::vector<std::string> names;
  names.reserve(info.nlinks);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(path_, p, "cannot list group");
    std::vector<char> buf(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, buf.data(), buf.size(),
                           H5P_DEFAULT) < 0)
      fail(path_, p, "cannot list group");
    names.emplace_back(buf.data(), static_cast<std::size_t>(len));
  }
  return names;
}

}  // namespace dicamp::campaign
