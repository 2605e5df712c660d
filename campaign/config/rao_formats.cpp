#include "campaign/config/rao_formats.hpp"

#include <filesystem>

#include "campaign/io/motion_io.hpp"
#include "core/error.hpp"
#include "core/name_table.hpp"

// The readers: rao_wamit.cpp (WAMIT .4), rao_capytaine.cpp (Capytaine netCDF-4), motion_io.cpp
// (dicamp CSV); the axis and sign conversion they share: rao_convention.cpp.
namespace dicamp::campaign {
namespace {
enum class RaoFormat { csv, wamit4, capytaine_nc };
constexpr core::NameTable<RaoFormat, 3> kRaoFormatExtensions = {
    {{".csv", RaoFormat::csv}, {".4", RaoFormat::wamit4}, {".nc", RaoFormat::capytaine_nc}}};
}  // namespace

core::RaoTable read_rao_file(const std::string& path, const RaoFileOptions& opt) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const auto format = core::find_by_name(kRaoFormatExtensions, ext);
  if (!format)
    throw InputError(path + ": unknown RAO file extension '" + ext + "': valid are " +
                     core::joined_names(kRaoFormatExtensions) +
                     " (dicamp CSV, WAMIT .4 motion RAOs, Capytaine netCDF-4)");
  switch (*format) {
    case RaoFormat::csv:
      return read_rao_csv(path);
    case RaoFormat::wamit4:
      return read_wamit_rao4(path, {opt.wamit_ulen_m, opt.speed_kn});
    case RaoFormat::capytaine_nc:
      return read_capytaine_netcdf(path, {opt.capytaine_variable, opt.speed_kn});
  }
  throw InputError(path + ": unknown RAO file format");
}

}  // namespace dicamp::campaign
