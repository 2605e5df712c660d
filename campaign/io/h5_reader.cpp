// H5Reader (h5_io.hpp): datasets, attributes and groups of an HDF5 file (its seal checked first
// with H5Open::sealed).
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

using namespace h5_detail;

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
  if (offset > n || count > n - offset)
    fail(path_, p, "slice beyond the end of the dataset", false);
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
