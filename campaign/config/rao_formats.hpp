// RAO files as users have them: WAMIT `.4` motion RAO text files and Capytaine netCDF-4
// datasets, converted to dicamp's RaoTable (core/rao.hpp: x forward, y starboard, z down,
// heading 0 = waves from the bow, phase = lead over the wave elevation at the reference point
// with e^{+i omega t}). read_rao_file picks the reader from the file extension.
//
// Both programs use x forward, y to PORT, z UP and give the wave direction as the direction
// the waves travel TO (beta, measured from +x towards +y). The conversion, derived in
// rao_convention.cpp, is:
//   heading = 180 deg - beta (mod 360);
//   surge, roll unchanged; sway, heave, pitch, yaw sign-reversed (axes turned 180 deg about x);
//   WAMIT: rotations divided by ULEN (file is per A/ULEN); phase convention e^{+i omega t} as ours;
//   Capytaine: dimensional; e^{-i omega t}, so the value is complex-conjugated.
// Neither file says where its reference point is: the user must have run the solver with its
// origin (WAMIT: global and body origin, XBODY = 0; Capytaine: mesh origin and rotation_center)
// at the ship reference point (midships, centreline, waterline). That cannot be checked here.
#pragma once

#include <string>

#include "core/rao.hpp"

namespace dicamp::campaign {

struct WamitOptions {
  // WAMIT's ULEN (m) with which the run non-dimensionalised the file: rotations are stored per
  // A/ULEN. Required (no default: a wrong value silently rescales every rotation).
  double ulen_m = 0.0;
  // WAMIT is a zero-speed code: the file is one speed level, placed at this speed (kn, >= 0).
  double speed_kn = 0.0;
};

// WAMIT `.4` (User Manual v7, "Output files", numeric file 4, motion RAOs). One record a line:
//   PER BETA I Mod(Xi) Pha(Xi) Re(Xi) Im(Xi)
// PER period (s; WAMIT's default IPEROUT = 1: the first column must be the period), BETA wave
// direction (deg), I mode 1..6. Lines with PER = 0 (infinite period, omega = 0) or PER < 0
// (zero period, omega = infinity) are skipped: the table holds its end values beyond its
// frequency range anyway. Every (period, beta) must list all six modes once, and the file must
// be a full period x beta grid. Errors are InputError "file:line: ...".
core::RaoTable read_wamit_rao4(const std::string& path, const WamitOptions& opt);

struct CapytaineOptions {
  std::string variable = "RAO";  // the data variable holding the RAO
  double speed_kn = 0.0;         // the speed level the table is placed at (kn, >= 0)
};

// Capytaine dataset written by cpt.export_dataset(path, ds, format="netcdf") (or
// separate_complex_values(ds).to_netcdf(path)) after ds["RAO"] = cpt.post_pro.rao(ds).
// Required: a float variable `variable` whose dimensions are, in any order,
//   omega (rad/s), wave_direction (rad), radiating_dof (or influenced_dof) and complex (size 2),
// each with a coordinate variable (radiating_dof: labels Surge, Sway, Heave, Roll, Pitch, Yaw;
// complex: "re", "im", or absent meaning re, im); any other dimension must have size 1.
// omega = 0 or infinity is skipped (as for WAMIT). A `units` attribute on omega or
// wave_direction must be rad/s or rad. Errors are InputError "file: variable 'x': ...".
core::RaoTable read_capytaine_netcdf(const std::string& path, const CapytaineOptions& opt);

struct RaoFileOptions {
  double wamit_ulen_m = 0.0;               // required for .4 files
  double speed_kn = 0.0;                   // speed level of .4 and .nc files (CSV has its own)
  std::string capytaine_variable = "RAO";  // for .nc files
};

// Described keys (core/param.hpp) beside a [hull] table's rao_file. The speed stays in knots
// here: it selects a level of the file, which is tabulated in knots.
template <class V>
void describe(V& v, RaoFileOptions& o) {
  v.number({"rao_length_m", "WAMIT .4 files: the ULEN their RAOs are made dimensionless with",
            core::Rule::range(0.0, 1e4)},
           o.wamit_ulen_m);
  v.number({"rao_speed_kn", "WAMIT .4 / Capytaine .nc: the ship speed of the file's RAOs",
            core::Rule::range(0.0, 60.0)},
           o.speed_kn);
  v.text({"rao_variable", "Capytaine .nc: the variable holding the RAOs"}, o.capytaine_variable);
}

// .csv -> read_rao_csv (campaign/io/motion_io.hpp), .4 -> read_wamit_rao4, .nc ->
// read_capytaine_netcdf. Any other extension is an InputError listing the valid ones.
core::RaoTable read_rao_file(const std::string& path, const RaoFileOptions& opt);

}  // namespace dicamp::campaign
