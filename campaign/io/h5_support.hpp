// What the HDF5 reader and writer (h5_writer.cpp, h5_reader.cpp) share: the error messages
// ("<file>: <object>: <what> (HDF5: <message>)"), path and dataspace helpers, string reading and
// the seal (h5_seal.cpp). Internal to campaign/io: h5_io.hpp is the interface.
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/io/h5_id.hpp"

namespace dicamp::campaign::h5_detail {

using Id = H5Id;

// Thread-safe HDF5 keeps the automatic error printer per thread: switch it off in each thread.
void silence_hdf5();
// The innermost message of this thread's HDF5 error stack (then cleared), or "".
std::string take_hdf5_message();
// "<file>: <object>: <what> (HDF5: <message>)"; object may be empty for file-level errors.
[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what,
                       bool with_hdf5_message = true);
std::string normalize(const std::string& path);
std::string attr_label(const std::string& object, const std::string& name);
// True if every link along `p` exists and the final one resolves to an object.
bool object_exists(hid_t file, const std::string& p);
hid_t file_access_plist();
// Link-creation property list that creates missing parent groups.
Id intermediate_groups_lcpl(const std::string& file, const std::string& p);
hid_t vlen_utf8_string_type();
herr_t reclaim_vlen(hid_t type, hid_t space, void* buf);
std::vector<std::size_t> extent(const std::string& file, const std::string& p, hid_t space);
std::size_t element_count(const std::string& file, const std::string& p, hid_t space);

inline constexpr std::size_t kSealBytes = 512;  // the smallest user block HDF5 allows
// The user block that seals `image` (h5_seal.cpp).
std::vector<char> seal_of(const std::vector<char>& image);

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

}  // namespace dicamp::campaign::h5_detail
