#!/usr/bin/python3
"""Writes the RAO-format fixtures of tests/unit/test_rao_formats.cpp from ONE hand example.

Run from this directory with Debian's /usr/bin/python3 (numpy, h5py):
    /usr/bin/python3 make_fixtures.py
It writes hand_example.csv (dicamp convention, read by read_rao_csv), hand_example.4 (WAMIT)
and hand_example.nc (Capytaine netCDF-4). The test only reads the committed files; python is
not needed at ctest time.

Hand example (dicamp convention, core/rao.hpp): periods 5, 8, 12 s; headings 0, 90, 150 deg
(head, beam from starboard, stern quartering from starboard); speed 0. For DOF d (0 surge ..
5 yaw), period index iw and heading index ih:
    amplitude = (0.1 (d + 1) + 0.05 iw + 0.01 ih)   [m/m for d < 3, deg/m for d >= 3]
    phase     = 10 d + 20 iw + 30 ih - 60            [deg, lead over the elevation]
All values are distinct and no phase is a multiple of 90 deg, so a sign, conjugation, DOF or
axis mix-up changes some value.

Conversion written here by hand (independently of campaign/config/rao_formats.cpp), solver axes
x forward, y port, z up, beta = direction the waves travel to:
    beta = 180 - heading (deg);  value_solver = sign_d * H_dicamp, sign = (+, -, -, +, -, -)
    WAMIT: rotations per A/ULEN with ULEN = 100 m (value * 100), phase convention e^{+iwt}
    Capytaine: rad per m, e^{-iwt} -> complex conjugate; wave_direction in rad.
The .4 carries two extra lines at PER = -1 and PER = 0 (WAMIT's omega = infinity and omega = 0
limits) that the reader must skip, periods in decreasing order and betas unsorted, and the .nc
stores the DOFs in Capytaine's alphabetical order, so the readers' sorting is exercised.
The .nc is laid out as netCDF-C writes netCDF-4 (dimension scales named after the dimensions,
attached to the variable: DIMENSION_LIST), dims (omega, wave_direction, radiating_dof, complex)
as capytaine.io.xarray.separate_complex_values + to_netcdf produce; h5py is used because the
netCDF4/xarray modules are not installed here.
"""
import cmath
import math

import h5py
import numpy as np

PERIODS = [5.0, 8.0, 12.0]
HEADINGS = [0.0, 90.0, 150.0]
DOFS = ["surge", "sway", "heave", "roll", "pitch", "yaw"]
SIGN = [1, -1, -1, 1, -1, -1]
ULEN = 100.0


def amp(d, iw, ih):
    return 0.1 * (d + 1) + 0.05 * iw + 0.01 * ih


def phase_deg(d, iw, ih):
    return 10.0 * d + 20.0 * iw + 30.0 * ih - 60.0


def dicamp_value(d, iw, ih):
    """Complex RAO in dicamp units: m/m or rad/m."""
    a = amp(d, iw, ih) * (1.0 if d < 3 else math.pi / 180.0)
    return cmath.rect(a, math.radians(phase_deg(d, iw, ih)))


def write_csv():
    cols = ["omega_rad_s", "heading_deg", "speed_kn"]
    for d, name in enumerate(DOFS):
        cols += [f"{name}_amp_{'m_per_m' if d < 3 else 'deg_per_m'}", f"{name}_phase_deg"]
    with open("hand_example.csv", "w") as f:
        f.write("# hand example of make_fixtures.py (dicamp convention)\n")
        f.write(",".join(cols) + "\n")
        for ih, h in enumerate(HEADINGS):
            for iw in reversed(range(len(PERIODS))):  # omega increasing = period decreasing
                row = [repr(2 * math.pi / PERIODS[iw]), repr(h), "0"]
                for d in range(6):
                    row += [repr(amp(d, iw, ih)), repr(phase_deg(d, iw, ih))]
                f.write(",".join(row) + "\n")


def write_wamit():
    lines = []
    for per in (-1.0, 0.0):  # limits the reader skips
        for i in range(1, 7):
            lines.append(f"{per: .6E} {180.0: .6E} {i:5d}  1.0E+00  0.0E+00  1.0E+00  0.0E+00")
    for iw in reversed(range(len(PERIODS))):
        for ih in (1, 0, 2):
            beta = 180.0 - HEADINGS[ih]
            for d in range(6):
                x = SIGN[d] * dicamp_value(d, iw, ih) * (ULEN if d >= 3 else 1.0)
                lines.append(f"{PERIODS[iw]: .16E} {beta: .16E} {d + 1:5d} {abs(x): .16E} "
                             f"{math.degrees(cmath.phase(x)): .16E} {x.real: .16E} {x.imag: .16E}")
    with open("hand_example.4", "w") as f:
        f.write("\n".join(lines) + "\n")


def write_netcdf():
    omega = np.array([2 * math.pi / p for p in reversed(PERIODS)])
    beta = np.array([math.pi - math.radians(h) for h in HEADINGS])
    labels = ["Heave", "Pitch", "Roll", "Surge", "Sway", "Yaw"]  # Capytaine's alphabetical order
    rao = np.zeros((len(omega), len(beta), 6, 2))
    for jw in range(len(omega)):
        iw = len(PERIODS) - 1 - jw
        for ih in range(len(beta)):
            for k, lab in enumerate(labels):
                d = [n.capitalize() for n in DOFS].index(lab)
                x = (SIGN[d] * dicamp_value(d, iw, ih)).conjugate()  # e^{-iwt}
                rao[jw, ih, k] = (x.real, x.imag)
    with h5py.File("hand_example.nc", "w") as f:
        f.attrs["capytaine_version"] = "hand example (make_fixtures.py)"
        f.attrs["incoming_waves_convention"] = "Nemoh"
        f["omega"] = omega
        f["omega"].attrs["units"] = np.bytes_("rad/s")
        f["wave_direction"] = beta
        f["wave_direction"].attrs["units"] = np.bytes_("rad")
        f.create_dataset("radiating_dof", data=labels, dtype=h5py.string_dtype())
        f.create_dataset("complex", data=["re", "im"], dtype=h5py.string_dtype())
        f["RAO"] = rao
        dims = ["omega", "wave_direction", "radiating_dof", "complex"]
        for name in dims:
            f[name].make_scale(name)
        for i, name in enumerate(dims):
            f["RAO"].dims[i].attach_scale(f[name])
        # Same numbers without the complex dimension: "missing complex dim" must be an error.
        f["RAO_no_complex"] = rao[..., 0]
        for i, name in enumerate(dims[:3]):
            f["RAO_no_complex"].dims[i].attach_scale(f[name])
        f["RAO_int"] = rao.astype(np.int32)
        for i, name in enumerate(dims):
            f["RAO_int"].dims[i].attach_scale(f[name])


if __name__ == "__main__":
    write_csv()
    write_wamit()
    write_netcdf()
