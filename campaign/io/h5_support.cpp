#include "campaign/io/h5_support.hpp"

#include <cstdio>
#include <string>

#include "core/error.hpp"

namespace dicamp::campaign::h5_detail {

void silence_hdf5() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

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

[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what,
                       bool with_hdf5_message) {
  std::string msg = file + ": ";
  if (!object.empty()) msg += object + ": ";
  msg += what;
  const std::string detail = with_hdf5_message ? take_hdf5_message() : std::string();
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  throw RunError(msg);
}

std::string normalize(const std::string& path) {
  std::string p = path.empty() || path.front() != '/' ? "/" + path : path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

std::string attr_label(const std::string& object, const std::string& name) {
  return object + " attribute '" + name + "'";
}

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

}  // namespace dicamp::campaign::h5_detail
