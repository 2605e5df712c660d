// Capytaine netCDF-4 RAO datasets (rao_formats.hpp: read_capytaine_netcdf), read through the
// HDF5 C API (a netCDF-4 file is an HDF5 file).
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "campaign/config/rao_convention.hpp"
#include "campaign/config/rao_formats.hpp"
#include "campaign/io/h5_id.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/types.hpp"

namespace dicamp::campaign {
namespace {

using namespace rao_detail;

static_assert(std::is_same_v<hid_t, std::int64_t>, "hid_t assumed 64-bit as in h5_writer.cpp");

using Hid = H5Id;  // campaign/io/h5_id.hpp

herr_t close_object(hid_t id) { return H5Oclose(id); }

// Errors name the file and the variable: "f.nc: variable 'RAO': ...".
struct NcContext {
  std::string path;
  hid_t file = -1;
  [[noreturn]] void fail(const std::string& variable, const std::string& what) const {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(path + ": variable '" + variable + "': " + what);
  }
};

Hid open_netcdf4(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our messages, not HDF5's stack on stderr
  if (!std::filesystem::exists(path)) throw InputError("no such file: " + path);
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(path +
                     ": not a netCDF-4 (HDF5) file, or truncated; netCDF-3 files are not read: "
                     "write with cpt.export_dataset(path, ds, format=\"netcdf\") and the netCDF4 "
                     "or h5netcdf engine");
  }
  Hid f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.ok()) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(path + ": cannot open as netCDF-4 (HDF5): damaged or truncated file");
  }
  return f;
}

std::vector<std::string> root_variables(hid_t file) {
  std::vector<std::string> names;
  H5Literate(
      file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t g, const char* name, const H5L_info_t*, void* data) -> herr_t {
        const Hid obj(H5Oopen(g, name, H5P_DEFAULT), close_object);
        if (obj.ok() && H5Iget_type(obj.get()) == H5I_DATASET)
          static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  H5Eclear2(H5E_DEFAULT);
  return names;
}

Hid open_variable(const NcContext& nc, const std::string& name) {
  if (H5Lexists(nc.file, name.c_str(), H5P_DEFAULT) <= 0) {
    std::string list;
    for (const auto& v : root_variables(nc.file)) list += (list.empty() ? "" : ", ") + v;
    nc.fail(name, "not found in the file (variables: " + list + ")");
  }
  Hid d(H5Dopen2(nc.file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) nc.fail(name, "is not a dataset");
  return d;
}

std::vector<std::size_t> shape_of(const NcContext& nc, const std::string& name, hid_t dset) {
  Hid space(H5Dget_space(dset), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) nc.fail(name, "cannot read its shape");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

H5T_class_t type_class(hid_t dset) {
  Hid type(H5Dget_type(dset), H5Tclose);
  return type.ok() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
}

// netCDF-4 names a variable's dimensions through HDF5 dimension scales: the attribute
// DIMENSION_LIST holds, per axis, references to the scale datasets, whose names are the netCDF
// dimension names (read here directly, so libhdf5_hl's H5DS API is not needed).
std::vector<std::string> dimension_names(const NcContext& nc, const std::string& name, hid_t dset,
                                         std::size_t rank) {
  if (H5Aexists(dset, "DIMENSION_LIST") <= 0)
    nc.fail(name, "has no DIMENSION_LIST attribute (no named dimensions: not written by netCDF-4)");
  Hid attr(H5Aopen(dset, "DIMENSION_LIST", H5P_DEFAULT), H5Aclose);
  Hid vlen(H5Tvlen_create(H5T_STD_REF_OBJ), H5Tclose);
  Hid space(attr.ok() ? H5Aget_space(attr.get()) : -1, H5Sclose);
  std::vector<hvl_t> lists(rank);
  if (!attr.ok() || !vlen.ok() || !space.ok() ||
      H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(rank) ||
      H5Aread(attr.get(), vlen.get(), lists.data()) < 0)
    nc.fail(name, "unreadable DIMENSION_LIST attribute");
  std::vector<std::string> names;
  for (const hvl_t& l : lists) {
    std::string dim;
    if (l.len >= 1) {
      hobj_ref_t ref = static_cast<const hobj_ref_t*>(l.p)[0];
      Hid obj(H5Rdereference2(dset, H5P_DEFAULT, H5R_OBJECT, &ref), close_object);
      std::array<char, 256> buf{};
      if (obj.ok() && H5Iget_name(obj.get(), buf.data(), buf.size()) > 0) dim = buf.data();
    }
    if (const auto slash = dim.rfind('/'); slash != std::string::npos) dim.erase(0, slash + 1);
    if (dim.empty()) nc.fail(name, "a DIMENSION_LIST entry does not resolve to a dimension");
    names.push_back(dim);
  }
#if H5_VERSION_GE(1, 12, 0)
  H5Treclaim(vlen.get(), space.get(), H5P_DEFAULT, lists.data());
#else
  H5Dvlen_reclaim(vlen.get(), space.get(), H5P_DEFAULT, lists.data());
#endif
  return names;
}

std::vector<double> read_doubles(const NcContext& nc, const std::string& name, hid_t dset,
                                 std::size_t count) {
  std::vector<double> out(count);
  if (count > 0 && H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    nc.fail(name, "cannot read its values (damaged or truncated file?)");
  return out;
}

std::size_t product(const std::vector<std::size_t>& dims) {
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

// 1-D numeric coordinate variable of `size` values.
std::vector<double> read_coordinate(const NcContext& nc, const std::string& name,
                                    std::size_t size) {
  const Hid d = open_variable(nc, name);
  const auto dims = shape_of(nc, name, d.get());
  const auto cls = type_class(d.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) nc.fail(name, "must be numeric");
  if (dims.size() != 1 || dims[0] != size)
    nc.fail(name, "must be 1-D of the dimension's length " + std::to_string(size));
  return read_doubles(nc, name, d.get(), size);
}

// A string read from HDF5 memory of `type` (variable or fixed length), NUL/space padding cut.
std::string string_from(hid_t type, const char* p, std::size_t fixed_size) {
  if (H5Tis_variable_str(type) > 0) return p ? std::string(p) : std::string();
  std::string s(p, strnlen(p, fixed_size));
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// 1-D string coordinate (netCDF NC_STRING = HDF5 variable-length string, or fixed-length).
std::vector<std::string> read_labels(const NcContext& nc, const std::string& name,
                                     std::size_t size) {
  const Hid d = open_variable(nc, name);
  const auto dims = shape_of(nc, name, d.get());
  Hid type(H5Dget_type(d.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING || dims.size() != 1 || dims[0] != size)
    nc.fail(name, "must be a 1-D string coordinate of length " + std::to_string(size));
  const bool vlen = H5Tis_variable_str(type.get()) > 0;
  const std::size_t width = vlen ? sizeof(char*) : H5Tget_size(type.get());
  std::vector<char> buf(width * size + 1, '\0');
  Hid space(H5Dget_space(d.get()), H5Sclose);
  if (H5Dread(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    nc.fail(name, "cannot read its labels");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < size; ++i) {
    const char* item = vlen ? reinterpret_cast<char**>(buf.data())[i] : buf.data() + i * width;
    out.push_back(string_from(type.get(), item, width));
  }
#if H5_VERSION_GE(1, 12, 0)
  if (vlen) H5Treclaim(type.get(), space.get(), H5P_DEFAULT, buf.data());
#else
  if (vlen) H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, buf.data());
#endif
  return out;
}

// Scalar string attribute on an object (netCDF writes NC_CHAR text as fixed-length strings).
std::optional<std::string> string_attribute(hid_t obj, const char* attr_name) {
  if (H5Aexists(obj, attr_name) <= 0) return std::nullopt;
  Hid attr(H5Aopen(obj, attr_name, H5P_DEFAULT), H5Aclose);
  Hid type(attr.ok() ? H5Aget_type(attr.get()) : -1, H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(type.get()) > 0) {
    char* p = nullptr;
    if (H5Aread(attr.get(), type.get(), &p) < 0) return std::nullopt;
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t width = H5Tget_size(type.get());
  std::vector<char> buf(width + 1, '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) return std::nullopt;
  return string_from(type.get(), buf.data(), width);
}

// A stated unit other than the expected one is a convention we would otherwise misread.
void check_units(const NcContext& nc, const std::string& name,
                 std::initializer_list<const char*> ok) {
  const Hid d = open_variable(nc, name);
  const auto units = string_attribute(d.get(), "units");
  if (!units) return;
  for (const char* u : ok)
    if (*units == u) return;
  nc.fail(name, "units = '" + *units + "': expected " + *ok.begin());
}

// Where each required dimension sits in the RAO variable, and its length.
struct RaoLayout {
  std::vector<std::size_t> shape;
  std::vector<std::size_t> stride;  // row-major strides of `shape`
  int omega = -1, direction = -1, dof = -1, complex = -1;
  std::string dof_dim;
};

RaoLayout rao_layout(const NcContext& nc, const std::string& var, hid_t dset) {
  RaoLayout l;
  l.shape = shape_of(nc, var, dset);
  const auto names = dimension_names(nc, var, dset, l.shape.size());
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    const std::string& n = names[i];
    const bool is_dof = (n == "radiating_dof" || n == "influenced_dof") && l.dof < 0;
    if (n == "omega") {
      l.omega = i;
    } else if (n == "wave_direction") {
      l.direction = i;
    } else if (n == "complex") {
      l.complex = i;
    } else if (is_dof) {
      l.dof = i;
      l.dof_dim = n;
    } else if (l.shape[i] != 1) {
      nc.fail(var, "dimension '" + n + "' has length " + std::to_string(l.shape[i]) +
                       ": only omega, wave_direction, radiating_dof and complex may have more "
                       "than one value (select one with ds.sel(" +
                       n + "=...))");
    }
  }
  auto need = [&](int idx, const char* what) {
    if (idx < 0)
      nc.fail(var, std::string("dimension '") + what +
                       "' missing (dims must be omega, "
                       "wave_direction, radiating_dof, complex in any order)");
  };
  need(l.omega, "omega");
  need(l.direction, "wave_direction");
  need(l.dof, "radiating_dof");
  need(l.complex, "complex");
  if (l.shape[l.complex] != 2)
    nc.fail(var, "dimension 'complex' has length " + std::to_string(l.shape[l.complex]) +
                     ": must be 2 (real, imaginary)");
  l.stride.assign(l.shape.size(), 1);
  for (int i = static_cast<int>(l.shape.size()) - 2; i >= 0; --i)
    l.stride[i] = l.stride[i + 1] * l.shape[i + 1];
  return l;
}

// File index of each dicamp DOF along the dof dimension (labels as Capytaine's rigid_body_dofs).
std::array<std::size_t, 6> dof_indices(const NcContext& nc, const RaoLayout& l) {
  static constexpr std::array<const char*, 6> kLabels = {"Surge", "Sway",  "Heave",
                                                         "Roll",  "Pitch", "Yaw"};
  const auto labels = read_labels(nc, l.dof_dim, l.shape[l.dof]);
  std::array<std::size_t, 6> idx{};
  for (int d = 0; d < 6; ++d) {
    const auto it = std::find(labels.begin(), labels.end(), kLabels[d]);
    if (it == labels.end()) {
      std::string have;
      for (const auto& s : labels) have += (have.empty() ? "" : ", ") + s;
      nc.fail(l.dof_dim, std::string("no '") + kLabels[d] + "' label (has: " + have +
                             "); all six rigid-body DOFs are needed");
    }
    idx[d] = static_cast<std::size_t>(it - labels.begin());
  }
  return idx;
}

// Index of the real and imaginary parts along 'complex': its coordinate if present, else (re, im)
// as separate_complex_values writes it.
std::pair<std::size_t, std::size_t> complex_parts(const NcContext& nc) {
  if (H5Lexists(nc.file, "complex", H5P_DEFAULT) <= 0) return {0, 1};
  const Hid d = open_variable(nc, "complex");
  Hid type(H5Dget_type(d.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) return {0, 1};  // bare dimension
  const auto labels = read_labels(nc, "complex", 2);
  if (labels[0] == "re" && labels[1] == "im") return {0, 1};
  if (labels[0] == "im" && labels[1] == "re") return {1, 0};
  nc.fail("complex", "labels '" + labels[0] + "', '" + labels[1] + "': expected 're', 'im'");
}

// Capytaine 1.x could solve diffraction in a "WAMIT" convention (conjugated incident wave); the
// dataset says so in this global attribute. Only Capytaine's own ("Nemoh") convention is read.
void check_wave_convention(const NcContext& nc) {
  const auto conv = string_attribute(nc.file, "incoming_waves_convention");
  if (conv && *conv != "Nemoh")
    throw InputError(nc.path + ": global attribute incoming_waves_convention = '" + *conv +
                     "': only Capytaine's default 'Nemoh' convention is supported");
}

}  // namespace

core::RaoTable read_capytaine_netcdf(const std::string& path, const CapytaineOptions& opt) {
  check_speed(opt.speed_kn, path);
  const Hid file = open_netcdf4(path);
  const NcContext nc{path, file.get()};
  check_wave_convention(nc);
  const Hid var = open_variable(nc, opt.variable);
  if (type_class(var.get()) != H5T_FLOAT)
    nc.fail(opt.variable,
            "must be a floating-point array with the real and imaginary parts along a 'complex' "
            "dimension (cpt.export_dataset / separate_complex_values); a compound or integer "
            "type is not read");
  const RaoLayout l = rao_layout(nc, opt.variable, var.get());
  check_units(nc, "omega", {"rad/s", "rad s-1", "rad.s-1"});
  check_units(nc, "wave_direction", {"rad", "radian", "radians"});
  const auto omega = read_coordinate(nc, "omega", l.shape[l.omega]);
  const auto beta = read_coordinate(nc, "wave_direction", l.shape[l.direction]);
  const auto dofs = dof_indices(nc, l);
  const auto [re, im] = complex_parts(nc);
  const auto data = read_doubles(nc, opt.variable, var.get(), product(l.shape));

  // omega = 0 and omega = infinity are limit cases, skipped as for WAMIT's PER <= 0.
  std::vector<double> omegas;
  std::vector<std::size_t> omega_file_index;
  for (std::size_t i = 0; i < omega.size(); ++i) {
    if (omega[i] < 0 || std::isnan(omega[i]))
      nc.fail("omega", "value " + core::number_text(omega[i]) + ": frequencies must be >= 0");
    if (omega[i] == 0.0 || std::isinf(omega[i])) continue;
    omegas.push_back(omega[i]);
    omega_file_index.push_back(i);
  }
  if (omegas.empty()) nc.fail("omega", "no finite frequency > 0");
  std::vector<double> headings;
  for (double b : beta) headings.push_back(dicamp_heading_rad(b));
  const Axis w = sorted_axis(omegas), h = sorted_axis(headings);
  if (first_duplicate(w)) nc.fail("omega", "repeated frequency");
  if (const auto dup = first_duplicate(h)) {
    nc.fail("wave_direction", "values " + core::number_text(beta[dup->first]) + " and " +
                                  core::number_text(beta[dup->second]) +
                                  " rad are the same wave heading");
  }

  core::RaoTable t = empty_table(w, h, opt.speed_kn);
  for (std::size_t ih = 0; ih < h.values.size(); ++ih) {
    for (std::size_t iw = 0; iw < w.values.size(); ++iw) {
      const std::size_t base =
          omega_file_index[w.source[iw]] * l.stride[l.omega] + h.source[ih] * l.stride[l.direction];
      for (int d = 0; d < 6; ++d) {
        const std::size_t at = base + dofs[d] * l.stride[l.dof];
        const core::Complex x{data[at + re * l.stride[l.complex]],
                              data[at + im * l.stride[l.complex]]};
        if (!std::isfinite(x.real()) || !std::isfinite(x.imag()))
          nc.fail(opt.variable, "non-finite value");
        t.at(0, ih, iw, d) = to_dicamp(std::conj(x), d);  // e^{-i w t} -> e^{+i w t}
      }
    }
  }
  check_valid(t, path);
  return t;
}

}  // namespace dicamp::campaign
