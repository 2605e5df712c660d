// S-N curves as design standards state them: stress *ranges* in MPa on straight lines
// log10 N = log10 a_k - m_k log10 S (DNV-RP-C203 [DNVRPC203] section 2.4), with a thickness
// effect on the stress, converted to dicamp's canonical curve (fully reversed amplitudes in Pa,
// postproc/fatigue.hpp). The numbers come from the caller (campaign reads them from
// configs/sn_curves.toml); nothing here knows a standard's tables.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "postproc/fatigue.hpp"

namespace dicamp::postproc {

struct StandardSnCurve {
  // One line per segment, from low to high cycles: log10 of the intercept (S in MPa ranges) and
  // the slope m_k, increasing. Consecutive lines meet at the knee; the standards round log a to
  // three decimals, so the knee lies where the rounded lines cross (DNV's 1e7 within 0.1%),
  // which keeps each segment exactly the line the table states.
  std::vector<double> log_a;
  std::vector<double> slopes;
  // > 0: no damage beyond this many cycles (the curve is flat there: an endurance limit at
  // the stress of this cycle count); 0: the last line continues.
  double cutoff_cycles = 0.0;
  // DNV-RP-C203 eq. (2.4.3): log N = log a - m log(S (t / t_ref)^k) for t > t_ref, t = t_ref
  // below. k = 0: no thickness effect.
  double reference_thickness_mm = 25.0;
  double thickness_exponent = 0.0;
};

std::optional<std::string> validate(const StandardSnCurve& c, std::string_view prefix = "sn");

// (t / t_ref)^k for t > t_ref, else 1: the factor the stress range is multiplied by.
// thickness_mm <= 0 means "not given" (factor 1).
double thickness_factor(const StandardSnCurve& c, double thickness_mm);

// Cycles to failure at a stress range in MPa on the standard's lines (the largest N of the
// lines, which is the segment the range falls on), thickness-corrected, ignoring the cut-off:
// the reference the converted curve is checked against.
double standard_cycles(const StandardSnCurve& c, double range_mpa, double thickness_mm = 0.0);

// The canonical curve: amplitude = range / 2, Pa = 1e6 MPa; valid input required.
SnCurve make_sn_curve(const StandardSnCurve& c, double thickness_mm = 0.0);

// A detail-category curve (EN 1993-1-9 [EN1993-1-9] section 7.1): stress range
// detail_category_mpa at reference_cycles, then the slopes with their knees, as a Basquin
// curve in dicamp's units (amplitude = range / 2 in Pa).
BasquinParams detail_category_curve(double detail_category_mpa, double reference_cycles,
                                    std::vector<double> slopes, std::vector<double> knee_cycles,
                                    double cutoff_cycles);

}  // namespace dicamp::postproc
