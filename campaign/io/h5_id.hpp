// One HDF5 identifier owned by RAII (closed with its own H5*close on scope exit): the small
// layer the campaign's HDF5 readers and writers (h5_writer.cpp, h5_reader.cpp,
// rao_capytaine.cpp) share. Include it only where <hdf5.h> is included: the rest of dicamp does
// not see the HDF5 C API.
#pragma once

#include <hdf5.h>

#include <utility>

namespace dicamp::campaign {

class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~H5Id() {
    if (id_ >= 0) closer_(id_);
  }
  H5Id(H5Id&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

}  // namespace dicamp::campaign
